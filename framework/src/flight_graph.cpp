#include <trailscope/host/flight_graph.h>
#include <trailscope/packets.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <set>

namespace trailscope::host {

namespace {

// A parameter as YAML text that reads back as the same value (doubles with every digit).
std::string ParamText(const ParamValue& v) {
  if (auto d = std::get_if<double>(&v)) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", *d);
    std::string s = b;
    // A double that prints like an integer stays a double for the reader (3 -> 3.0).
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }
  return format_param(v);
}

// The producer of the input `port` of the graph's sink_run, else the first node that outputs
// `type_key`; -1 when neither.
int Producer(const ValidatedGraph& g, const std::string& port, const char* type_key,
             std::string* out_port) {
  for (const auto& n : g.nodes)
    if (n.node_class == "sink_run")
      for (const auto& c : n.inputs)
        if (c.port == port && c.spec.type_key == type_key) {
          *out_port = c.from_port;
          return c.from_node;
        }
  for (size_t i = 0; i < g.nodes.size(); ++i)
    if (g.nodes[i].cls)
      for (const auto& o : g.nodes[i].cls->contract.outputs)
        if (o.type_key == type_key) {
          *out_port = o.name;
          return static_cast<int>(i);
        }
  return -1;
}

}  // namespace

bool MakeFlightGraph(const ValidatedGraph& g, const FlightSpec& spec, std::string* yaml,
                     std::string* error) {
  int source = -1;
  for (size_t i = 0; i < g.nodes.size(); ++i)
    if (g.nodes[i].is_source()) {
      if (source >= 0) {
        *error = "the config has more than one source ('" + g.nodes[source].id + "', '" +
                 g.nodes[i].id + "'); fly replaces exactly one";
        return false;
      }
      source = static_cast<int>(i);
    }
  if (source < 0) {
    *error = "the config has no source node to replace";
    return false;
  }
  const std::string src = g.nodes[source].id;
  for (const auto& n : g.nodes)
    for (const char* taken : {"control", "flight"})
      if (n.id == taken) {
        *error =
            std::string("the config already has a node '") + taken + "', which fly adds; rename it";
        return false;
      }
  std::string trail_port, ground_port, validation_port;
  const int trail = Producer(g, "trail", TrailEstimate::kTypeKey, &trail_port);
  const int ground = Producer(g, "ground", GroundEstimate::kTypeKey, &ground_port);
  const int validation = Producer(g, "validation", Validation::kTypeKey, &validation_port);

  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  out << YAML::Key << "trailscope" << YAML::Value << 1;
  out << YAML::Key << "seed" << YAML::Value << g.seed;
  if (!g.camera_path.empty()) out << YAML::Key << "camera" << YAML::Value << g.camera_path;
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginSeq;
  auto from = [&](int node, const std::string& port) { return g.nodes[node].id + "/" + port; };
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const PlannedNode& n = g.nodes[i];
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << n.id;
    if (static_cast<int>(i) == source) {
      out << YAML::Key << "plugin" << YAML::Value << "source_trailsim_live";
      out << YAML::Key << "params" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "scenario" << YAML::Value << spec.scenario;
      out << YAML::Key << "seed" << YAML::Value << spec.world_seed;
      out << YAML::Key << "length_m" << YAML::Value << ParamText(spec.length_m);
      out << YAML::Key << "width" << YAML::Value << spec.width;
      out << YAML::Key << "height" << YAML::Value << spec.height;
      if (spec.simulated_realtime) {
        std::string ids = "control";
        for (const auto& m : g.nodes)
          if (!m.is_source() && m.node_class.compare(0, 5, "sink_") != 0) ids += "," + m.id;
        out << YAML::Key << "latency_nodes" << YAML::Value << ids;
      }
      out << YAML::EndMap;
      out << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "commands" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "from" << YAML::Value << "control/commands";
      out << YAML::Key << "back_edge" << YAML::Value << true;
      out << YAML::EndMap << YAML::EndMap;
      out << YAML::EndMap;
      continue;
    }
    out << YAML::Key << "plugin" << YAML::Value << n.plugin;
    out << YAML::Key << "node" << YAML::Value << n.node_class;
    if (n.on_error == OnError::kSkip) out << YAML::Key << "on_error" << YAML::Value << "skip";
    if (n.timeout_ms > 0)
      out << YAML::Key << "timeout_ms" << YAML::Value << ParamText(n.timeout_ms);
    const bool oracle = n.node_class == "depth_oracle";
    out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, value] : n.params.values()) {
      if (oracle && (name == "ground_truth" || name == "from_ports")) continue;
      out << YAML::Key << name << YAML::Value;
      if (std::holds_alternative<std::string>(value))
        out << YAML::DoubleQuoted << std::get<std::string>(value);
      else
        out << ParamText(value);
    }
    if (oracle) out << YAML::Key << "from_ports" << YAML::Value << true;
    out << YAML::EndMap;
    out << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
    for (const auto& c : n.inputs) {
      out << YAML::Key << c.port << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "from" << YAML::Value << from(c.from_node, c.from_port);
      if (c.back_edge) {
        out << YAML::Key << "back_edge" << YAML::Value << true;
      } else {
        out << YAML::Key << "sync" << YAML::Value << to_string(c.spec.sync);
        if (c.spec.max_age_ms > 0)
          out << YAML::Key << "max_age_ms" << YAML::Value << ParamText(c.spec.max_age_ms);
        out << YAML::Key << "queue_size" << YAML::Value << c.spec.queue_size;
        out << YAML::Key << "drop" << YAML::Value
            << (c.spec.drop == DropPolicy::kOldest ? "oldest" : "newest");
      }
      out << YAML::EndMap;
    }
    if (oracle) {
      out << YAML::Key << "gt_poses" << YAML::Value << src + "/gt_poses";
      out << YAML::Key << "gt_depth" << YAML::Value << src + "/gt_depth";
    }
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  // The controller: every frame, on the config's estimates; without a detector, straight ahead.
  out << YAML::BeginMap;
  out << YAML::Key << "id" << YAML::Value << "control";
  out << YAML::Key << "plugin" << YAML::Value << "controller_trail";
  out << YAML::Key << "params" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "straight" << YAML::Value << (trail < 0);
  out << YAML::EndMap;
  out << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "frames" << YAML::Value << src + "/frames";
  if (trail >= 0) out << YAML::Key << "trail" << YAML::Value << from(trail, trail_port);
  if (ground >= 0) {
    out << YAML::Key << "ground" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "from" << YAML::Value << from(ground, ground_port);
    out << YAML::Key << "sync" << YAML::Value << "latest_before";
    out << YAML::Key << "max_age_ms" << YAML::Value << 2000;
    out << YAML::EndMap;
  }
  if (validation >= 0)
    out << YAML::Key << "validation" << YAML::Value << from(validation, validation_port);
  out << YAML::EndMap << YAML::EndMap;
  // The scorer.
  out << YAML::BeginMap;
  out << YAML::Key << "id" << YAML::Value << "flight";
  out << YAML::Key << "plugin" << YAML::Value << "flight_scorer";
  out << YAML::Key << "params" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "scenario" << YAML::Value << spec.scenario;
  out << YAML::Key << "world_seed" << YAML::Value << spec.world_seed;
  out << YAML::Key << "config" << YAML::Value << YAML::DoubleQuoted << spec.config;
  out << YAML::EndMap;
  out << YAML::Key << "inputs" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "gt_flight" << YAML::Value << src + "/gt_flight";
  out << YAML::EndMap << YAML::EndMap;
  out << YAML::EndSeq << YAML::EndMap;
  if (!out.good()) {
    *error = std::string("cannot write the flight graph: ") + out.GetLastError();
    return false;
  }
  *yaml = std::string("# trailscope fly: the flight graph made from ") + spec.config + "\n" +
          out.c_str() + "\n";
  return true;
}

}  // namespace trailscope::host
