#include <trailscope/host/frame_sequence.h>
#include <trailscope/host/graph.h>
#include <trailscope/host/log.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace trailscope::host {

std::string Diagnostic::str() const {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line << ":" << column;
  os << ": error: " << message;
  return os.str();
}

namespace {

constexpr int kSchemaVersion = 1;

// The only node classes that may consume a gt_* port (issue 21): the oracle depth source, whose
// point is ground truth, and the closed-loop flight's scorer. No estimator sees ground truth.
const std::set<std::string> kGroundTruthConsumers = {"depth_oracle", "flight_scorer"};

// A message that quotes a huge value (a 1 MB string in a graph file) keeps its start, which names
// the key, and its end, which says what was expected; the middle is left out and counted.
std::string bounded(const std::string& message) {
  constexpr size_t kKeep = 240;
  if (message.size() <= 3 * kKeep) return message;
  return message.substr(0, kKeep) + "... (" + std::to_string(message.size() - 2 * kKeep) +
         " characters left out) ..." + message.substr(message.size() - kKeep);
}

class Checker {
 public:
  Checker(std::string file, std::vector<Diagnostic>* out) : file_(std::move(file)), out_(out) {}
  void error(const YAML::Node& at, const std::string& message) { error(at.Mark(), message); }
  void error(const YAML::Mark& m, const std::string& message) {
    out_->push_back(
        {file_, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, bounded(message)});
  }
  void error(const std::string& message) { out_->push_back({file_, 0, 0, bounded(message)}); }
  size_t count() const { return out_->size(); }

 private:
  std::string file_;
  std::vector<Diagnostic>* out_;
};

// Replaces ${input}, ${camera}, ${output}, ${graph_dir} in a scalar; unknown or unset variables are
// errors.
bool substitute(const std::string& in, const std::map<std::string, std::string>& vars,
                std::string* out, std::string* error) {
  out->clear();
  size_t i = 0;
  while (i < in.size()) {
    const size_t start = in.find("${", i);
    if (start == std::string::npos) {
      *out += in.substr(i);
      break;
    }
    *out += in.substr(i, start - i);
    const size_t end = in.find('}', start);
    if (end == std::string::npos) {
      *error = "unterminated variable in '" + in + "'";
      return false;
    }
    const std::string name = in.substr(start + 2, end - start - 2);
    auto it = vars.find(name);
    if (it == vars.end()) {
      *error = "unknown variable ${" + name + "} (known: input, camera, output, graph_dir)";
      return false;
    }
    if (it->second.empty()) {
      *error = "variable ${" + name + "} is not set (pass --" + name + " on the command line)";
      return false;
    }
    *out += it->second;
    i = end + 1;
  }
  return true;
}

bool parse_bool(const std::string& s, bool* v) {
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return *v = true, true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off")
    return *v = false, true;
  return false;
}
bool parse_int(const std::string& s, int64_t* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno || *end) return false;
  *v = x;
  return true;
}
bool parse_double(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (errno || *end) return false;
  *v = x;
  return true;
}

// Converts a scalar text to the declared type; empty string when fine, else the message.
std::string convert_param(const ParamSpec& spec, const std::string& text,
                          const std::string& base_dir, ParamValue* out) {
  switch (spec.type) {
    case ParamType::kBool: {
      bool b;
      if (!parse_bool(text, &b)) return "must be a bool (true/false), got '" + text + "'";
      *out = b;
      break;
    }
    case ParamType::kInt: {
      int64_t i;
      if (!parse_int(text, &i)) return "must be an integer, got '" + text + "'";
      *out = i;
      break;
    }
    case ParamType::kDouble: {
      double d;
      if (!parse_double(text, &d)) return "must be a number, got '" + text + "'";
      *out = d;
      break;
    }
    case ParamType::kPath:
      if (!text.empty() && fs::path(text).is_relative())
        *out = (fs::path(base_dir) / text).lexically_normal().string();
      else
        *out = text;
      break;
    case ParamType::kString:
    case ParamType::kEnum:
      *out = text;
      break;
  }
  return spec.check(*out);
}

std::string scalar_text(const YAML::Node& n) { return n.Scalar(); }

// The contract's defaults, then a node's `params:` mapping over them, each value converted and
// checked against its declaration (load_graph and ParseNodeParams: a graph file and a node's test
// get the same messages).
using TextOf = std::function<bool(const YAML::Node&, const std::string&, std::string*)>;
void ReadParams(const NodeContract& c, const std::string& id, const YAML::Node& ps,
                const std::string& base_dir, const TextOf& text_of, Checker& ck, Params* params) {
  for (const auto& spec : c.params) params->set(spec.name, spec.default_value);
  if (!ps) return;
  if (!ps.IsMap()) {
    ck.error(ps, "node '" + id + "': 'params' must be a mapping");
    return;
  }
  for (auto it = ps.begin(); it != ps.end(); ++it) {
    const std::string name = it->first.Scalar();
    const ParamSpec* spec = c.find_param(name);
    if (!spec) {
      std::string known;
      for (const auto& p : c.params) known += (known.empty() ? "" : ", ") + p.name;
      ck.error(it->first, "node '" + id + "' (" + c.name + "): unknown parameter '" + name +
                              "' (known: " + known + ")");
      continue;
    }
    std::string text;
    if (!text_of(it->second, "node '" + id + "' parameter '" + name + "'", &text)) continue;
    ParamValue v;
    if (auto e = convert_param(*spec, text, base_dir, &v); !e.empty())
      ck.error(it->second, "node '" + id + "' parameter '" + name + "' " + e);
    else
      params->set(name, v);
  }
}

}  // namespace

// A key given twice in one mapping is an error at its second place (yaml-cpp keeps both and reads
// the first, so the other would be ignored without a word). The walk keeps its own stack (a graph
// file may nest 100 000 deep) and visits an aliased node once (billion laughs stay linear).
void check_duplicate_keys(const YAML::Node& root, Checker& ck) {
  std::vector<YAML::Node> todo{root};
  std::set<int> seen;  // by mark position: an alias has its anchor's
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (!n.IsMap() && !n.IsSequence()) continue;
    if (!seen.insert(n.Mark().pos).second) continue;
    if (n.IsSequence()) {
      for (const auto& child : n) todo.push_back(child);
      continue;
    }
    std::map<std::string, YAML::Mark> keys;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (it->first.IsScalar()) {
        auto [first, fresh] = keys.emplace(it->first.Scalar(), it->first.Mark());
        if (!fresh)
          ck.error(it->first, "duplicate key '" + it->first.Scalar() + "' (first given at line " +
                                  std::to_string(first->second.line + 1) + ")");
      }
      todo.push_back(it->second);
    }
  }
}

bool load_graph(const std::string& file, const GraphOverrides& ov, PluginRegistry* registry,
                ValidatedGraph* graph, std::vector<Diagnostic>* diagnostics) {
  Checker ck(file, diagnostics);
  const size_t errors_before = diagnostics->size();
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    ck.error("graph file does not exist");
    return false;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    ck.error(e.mark, "YAML syntax error: " + e.msg);
    return false;
  } catch (const YAML::Exception& e) {
    ck.error(std::string("cannot read graph file: ") + e.what());
    return false;
  }
  if (!root.IsMap()) {
    ck.error(
        root,
        "a graph file must be a mapping with keys trailscope, seed, camera, plugin_paths, nodes");
    return false;
  }
  check_duplicate_keys(root, ck);

  ValidatedGraph g;
  g.file = fs::absolute(file).lexically_normal().string();
  g.dir = fs::path(g.file).parent_path().string();
  auto abs_cwd = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
  g.variables = {{"input", ov.input ? abs_cwd(*ov.input) : ""},
                 {"camera", ov.camera ? abs_cwd(*ov.camera) : ""},
                 {"output", ov.output ? abs_cwd(*ov.output) : ""},
                 {"graph_dir", g.dir}};

  // Scalars with variables substituted; reports the problem at the scalar's position.
  auto text_of = [&](const YAML::Node& n, const std::string& what, std::string* out) -> bool {
    if (!n.IsScalar()) {
      ck.error(n, what + " must be a scalar");
      return false;
    }
    std::string err;
    if (!substitute(scalar_text(n), g.variables, out, &err)) {
      ck.error(n, what + ": " + err);
      return false;
    }
    return true;
  };

  // ---- top level
  static const std::set<std::string> kTopKeys = {"trailscope", "seed", "camera", "plugin_paths",
                                                 "nodes"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!kTopKeys.count(k))
      ck.error(it->first, "unknown top-level key '" + k +
                              "' (expected trailscope, seed, camera, plugin_paths, nodes)");
  }
  if (!root["trailscope"]) {
    ck.error(root, "missing key 'trailscope' (the schema version, 1)");
  } else {
    int64_t v;
    if (!root["trailscope"].IsScalar() || !parse_int(root["trailscope"].Scalar(), &v))
      ck.error(root["trailscope"], "'trailscope' must be the schema version number (1)");
    else if (v != kSchemaVersion)
      ck.error(root["trailscope"],
               "schema version " + std::to_string(v) + " is not supported (this build reads 1)");
  }
  g.seed = 0;
  if (root["seed"]) {
    int64_t s;
    if (!root["seed"].IsScalar() || !parse_int(root["seed"].Scalar(), &s) || s < 0)
      ck.error(root["seed"], "'seed' must be a non-negative integer");
    else
      g.seed = static_cast<uint64_t>(s);
  }
  if (ov.seed) g.seed = *ov.seed;

  // Camera: --camera wins over the graph's camera:, which wins over camera.yaml in the input
  // folder.
  if (ov.camera) {
    g.camera_path = abs_cwd(*ov.camera);
  } else if (root["camera"]) {
    std::string c;
    if (text_of(root["camera"], "'camera'", &c) && !c.empty())
      g.camera_path =
          fs::path(c).is_relative() ? (fs::path(g.dir) / c).lexically_normal().string() : c;
  } else if (ov.input && !IsRosBag(*ov.input)) {  // a bag's own CameraInfo comes next, not a file
    const fs::path in = abs_cwd(*ov.input);
    const fs::path candidate = (fs::is_directory(in, ec) ? in : in.parent_path()) / "camera.yaml";
    if (fs::exists(candidate, ec)) g.camera_path = candidate.string();
  }
  g.variables["camera"] = g.camera_path;

  std::vector<std::string> graph_paths;
  if (YAML::Node pp = root["plugin_paths"]) {
    if (!pp.IsSequence()) {
      ck.error(pp, "'plugin_paths' must be a list of folders");
    } else {
      for (const auto& p : pp) {
        std::string s;
        if (text_of(p, "plugin path", &s))
          graph_paths.push_back(
              fs::path(s).is_relative() ? (fs::path(g.dir) / s).lexically_normal().string() : s);
      }
    }
  }
  g.search_paths = standard_search_paths(ov.plugin_paths, graph_paths);
  registry->set_search_paths(g.search_paths);

  // ---- nodes
  YAML::Node nodes = root["nodes"];
  if (!nodes) {
    ck.error(root, "missing key 'nodes' (the list of nodes)");
  } else if (!nodes.IsSequence()) {
    ck.error(nodes, "'nodes' must be a list");
    nodes.reset();
  }

  struct RawNode {
    YAML::Node node;
    std::string id;
    const NodeClassInfo* cls = nullptr;
    PlannedNode planned;
    std::vector<std::pair<YAML::Node, std::string>> input_refs;  // (yaml, port)
  };
  std::vector<RawNode> raw;
  std::map<std::string, int> index_of;
  static const std::set<std::string> kNodeKeys = {"id",     "plugin",   "node",      "inputs",
                                                  "params", "on_error", "timeout_ms"};

  if (nodes && nodes.IsSequence()) {
    for (const auto& n : nodes) {
      RawNode r;
      r.node.reset(n);
      if (!n.IsMap()) {
        ck.error(n,
                 "each node must be a mapping with keys id, plugin, node, inputs, params, "
                 "on_error, timeout_ms");
        continue;
      }
      for (auto it = n.begin(); it != n.end(); ++it)
        if (!kNodeKeys.count(it->first.Scalar()))
          ck.error(it->first, "unknown node key '" + it->first.Scalar() +
                                  "' (expected id, plugin, node, inputs, params, on_error, "
                                  "timeout_ms)");
      if (!n["id"] || !n["id"].IsScalar() || n["id"].Scalar().empty()) {
        ck.error(n, "node without an 'id'");
      } else {
        r.id = n["id"].Scalar();
        if (r.id.find_first_of("./ ") != std::string::npos)
          ck.error(n["id"], "node id '" + r.id + "' must not contain '.', '/' or spaces");
        if (index_of.count(r.id))
          ck.error(n["id"], "duplicate node id '" + r.id + "'");
        else
          index_of[r.id] = static_cast<int>(raw.size());
      }
      r.planned.id = r.id;
      if (!n["plugin"] || !n["plugin"].IsScalar()) {
        ck.error(n, "node '" + r.id + "' has no 'plugin'");
      } else {
        r.planned.plugin = n["plugin"].Scalar();
        std::string err;
        const PluginInfo* plugin = registry->find(r.planned.plugin, &err);
        if (!plugin) {
          ck.error(n["plugin"], "node '" + r.id + "': " + err);
        } else if (n["node"]) {
          r.planned.node_class = n["node"].Scalar();
          r.cls = plugin->find_class(r.planned.node_class);
          if (!r.cls) {
            std::string list;
            for (const auto& c : plugin->classes)
              list += (list.empty() ? "" : ", ") + c.contract.name;
            ck.error(n["node"], "plugin '" + plugin->name + "' has no node class '" +
                                    r.planned.node_class + "' (it has: " + list + ")");
          }
        } else if (plugin->classes.size() == 1) {
          r.cls = &plugin->classes[0];
          r.planned.node_class = r.cls->contract.name;
        } else {
          std::string list;
          for (const auto& c : plugin->classes)
            list += (list.empty() ? "" : ", ") + c.contract.name;
          ck.error(n["plugin"], "plugin '" + plugin->name +
                                    "' exports several node classes; choose one with 'node:' (" +
                                    list + ")");
        }
      }
      r.planned.cls = r.cls;
      if (YAML::Node oe = n["on_error"]) {
        const std::string v = oe.IsScalar() ? oe.Scalar() : "";
        if (v == "fail")
          r.planned.on_error = OnError::kFail;
        else if (v == "skip")
          r.planned.on_error = OnError::kSkip;
        else
          ck.error(oe, "'on_error' must be 'fail' or 'skip', got '" + v + "'");
      }
      if (YAML::Node to = n["timeout_ms"]) {
        double v = 0;
        bool ok = to.IsScalar();
        try {
          if (ok) v = to.as<double>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
        if (!ok || !(v > 0) || !std::isfinite(v))
          ck.error(to, "'timeout_ms' must be a positive number of milliseconds, got '" +
                           (to.IsScalar() ? to.Scalar() : std::string("a non-scalar")) + "'");
        else
          r.planned.timeout_ms = v;
      }
      raw.push_back(std::move(r));
    }
  }

  // --set overrides: node.param=value, checked like graph values (paths relative to the working
  // folder).
  std::map<std::string, std::map<std::string, std::string>> sets;  // node -> param -> text
  for (const auto& s : ov.sets) {
    const size_t dot = s.find('.'), eq = s.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq) {
      ck.error("--set " + s + ": expected node.param=value");
      continue;
    }
    const std::string node = s.substr(0, dot), param = s.substr(dot + 1, eq - dot - 1);
    if (!index_of.count(node)) {
      ck.error("--set " + s + ": no node '" + node + "' in the graph");
      continue;
    }
    sets[node][param] = s.substr(eq + 1);
  }

  // ---- params and inputs, per node (needs every node's contract for port checks)
  for (auto& r : raw) {
    if (!r.cls) continue;
    const NodeContract& c = r.cls->contract;
    Params& params = r.planned.params;
    ReadParams(c, r.id, r.node["params"], g.dir, text_of, ck, &params);
    for (const auto& [name, text] : sets[r.id]) {
      const ParamSpec* spec = c.find_param(name);
      if (!spec) {
        ck.error("--set " + r.id + "." + name + "=" + text + ": node '" + r.id + "' (" + c.name +
                 ") has no parameter '" + name + "'");
        continue;
      }
      ParamValue v;
      if (auto e = convert_param(*spec, text, fs::current_path().string(), &v); !e.empty())
        ck.error("--set " + r.id + "." + name + "=" + text + ": " + e);
      else
        params.set(name, v);
    }
    // Source nodes read --input as their `path`; sinks take the run flags.
    if (ov.input && r.planned.is_source() && c.find_param("path"))
      params.set("path", g.variables["input"]);
    if (c.name == "sink_run")
      for (const auto& [k, v] : ov.sink_flags)
        if (const ParamSpec* spec = c.find_param(k)) {
          ParamValue pv;
          if (convert_param(*spec, v, g.dir, &pv).empty()) params.set(k, pv);
        }

    YAML::Node ins = r.node["inputs"];
    std::set<std::string> connected,
        mentioned;  // a mentioned port that failed has its own error already
    if (ins && !ins.IsMap()) {
      ck.error(ins, "node '" + r.id + "': 'inputs' must be a mapping of port: node/port");
      ins.reset();
    }
    if (ins) {
      for (auto it = ins.begin(); it != ins.end(); ++it) {
        const std::string port = it->first.Scalar();
        mentioned.insert(port);
        const InputSpec* spec = c.find_input(port);
        if (!spec) {
          std::string known;
          for (const auto& i : c.inputs) known += (known.empty() ? "" : ", ") + i.name;
          ck.error(it->first, "node '" + r.id + "' (" + c.name + "): unknown input port '" + port +
                                  "' (known: " + (known.empty() ? "none" : known) + ")");
          continue;
        }
        Connection conn;
        conn.port = port;
        conn.spec = *spec;
        YAML::Node v = it->second, from;
        if (v.IsScalar()) {
          from.reset(v);
        } else if (v.IsMap()) {
          static const std::set<std::string> kInputKeys = {"from",       "sync", "max_age_ms",
                                                           "queue_size", "drop", "back_edge"};
          for (auto jt = v.begin(); jt != v.end(); ++jt)
            if (!kInputKeys.count(jt->first.Scalar()))
              ck.error(jt->first, "unknown input key '" + jt->first.Scalar() +
                                      "' (expected from, sync, max_age_ms, queue_size, drop, "
                                      "back_edge)");
          if (YAML::Node be = v["back_edge"]) {
            bool b = false;
            if (!be.IsScalar() || !parse_bool(be.Scalar(), &b)) {
              ck.error(be, "'back_edge' must be true or false");
            } else if (b) {
              conn.back_edge = true;
              // A back edge takes the producer's packet of the previous frame: no sync policy.
              for (const char* k : {"sync", "max_age_ms", "queue_size", "drop"})
                if (v[k])
                  ck.error(v[k], std::string("'") + k + "' does not apply to a back edge (input '" +
                                     port + "' of node '" + r.id +
                                     "' gets its producer's packet of the previous frame)");
              if (spec->sync == SyncPolicy::kTrigger)
                ck.error(be, "input '" + port + "' of node '" + r.id +
                                 "' is the node's trigger and cannot be a back edge");
            }
          }
          from.reset(v["from"]);
          if (!from) {
            ck.error(v, "input '" + port + "' of node '" + r.id + "' has no 'from'");
          } else if (!from.IsScalar()) {
            // Empty, null, a list or a map: never a connection, and never silently none.
            ck.error(from, "input '" + port + "' of node '" + r.id +
                               "': 'from' must be node/port, got " +
                               (from.IsNull()       ? "nothing"
                                : from.IsSequence() ? "a list"
                                                    : "a mapping"));
            from.reset();
          }
          if (YAML::Node s = v["sync"]) {
            SyncPolicy p;
            if (!s.IsScalar() || !parse_sync_policy(s.Scalar(), &p))
              ck.error(s, "'sync' must be trigger, exact, latest_before or queue, got '" +
                              (s.IsScalar() ? s.Scalar() : std::string("?")) + "'");
            else
              conn.spec.sync = p;
          }
          if (YAML::Node a = v["max_age_ms"]) {
            double d;
            if (!a.IsScalar() || !parse_double(a.Scalar(), &d) || d < 0)
              ck.error(a, "'max_age_ms' must be a number >= 0");
            else
              conn.spec.max_age_ms = d;
          }
          if (YAML::Node q = v["queue_size"]) {
            int64_t n;
            if (!q.IsScalar() || !parse_int(q.Scalar(), &n) || n < 1 || n > 100000)
              ck.error(q, "'queue_size' must be an integer in [1, 100000]");
            else
              conn.spec.queue_size = static_cast<int>(n);
          }
          if (YAML::Node d = v["drop"]) {
            const std::string s = d.IsScalar() ? d.Scalar() : "";
            if (s == "oldest")
              conn.spec.drop = DropPolicy::kOldest;
            else if (s == "newest")
              conn.spec.drop = DropPolicy::kNewest;
            else
              ck.error(d, "'drop' must be 'oldest' or 'newest', got '" + s + "'");
          }
        } else {
          ck.error(v, "input '" + port + "' must be 'node/port' or a mapping with 'from'");
          continue;
        }
        if (!from || !from.IsScalar()) continue;
        const std::string ref = from.Scalar();
        const size_t slash = ref.find('/');
        if (slash == std::string::npos) {
          ck.error(from, "input '" + port + "': '" + ref + "' must be node/port");
          continue;
        }
        const std::string src = ref.substr(0, slash), src_port = ref.substr(slash + 1);
        auto sit = index_of.find(src);
        if (sit == index_of.end()) {
          ck.error(from, "input '" + port + "' of node '" + r.id + "': no node '" + src +
                             "' in the graph");
          continue;
        }
        const RawNode& producer = raw[sit->second];
        if (!producer.cls) continue;  // its own error is reported already
        const OutputSpec* out = producer.cls->contract.find_output(src_port);
        if (!out) {
          std::string known;
          for (const auto& o : producer.cls->contract.outputs)
            known += (known.empty() ? "" : ", ") + o.name;
          ck.error(from, "input '" + port + "' of node '" + r.id + "': node '" + src + "' (" +
                             producer.cls->contract.name + ") has no output port '" + src_port +
                             "' (it has: " + (known.empty() ? "none" : known) + ")");
          continue;
        }
        if (out->type_key != spec->type_key) {
          ck.error(from, "input '" + port + "' of node '" + r.id + "' takes " + spec->type_key +
                             " but " + src + "/" + src_port + " gives " + out->type_key);
          continue;
        }
        // Ground truth (gt_* ports of a simulated source) is for scoring, never for estimating.
        if (src_port.compare(0, 3, "gt_") == 0 && !kGroundTruthConsumers.count(c.name)) {
          ck.error(from, "input '" + port + "' of node '" + r.id + "' (" + c.name + "): " + ref +
                             " is ground truth; only depth_oracle and flight_scorer may take gt_* "
                             "ports");
          continue;
        }
        conn.from_node = sit->second;
        conn.from_port = src_port;
        connected.insert(port);
        r.planned.inputs.push_back(conn);
      }
    }
    for (const auto& spec : c.inputs)
      if (spec.required && !mentioned.count(spec.name))
        ck.error(r.node, "node '" + r.id + "' (" + c.name + "): required input '" + spec.name +
                             "' (" + spec.type_key + ") is not connected");
    int triggers = 0, forward = 0;
    for (const auto& conn : r.planned.inputs) {
      if (conn.back_edge) continue;
      ++forward;
      triggers += conn.spec.sync == SyncPolicy::kTrigger;
    }
    if (c.is_source()) {
      // A source runs without a trigger, once a round: what it takes can only come back to it.
      for (const auto& conn : r.planned.inputs)
        if (!conn.back_edge)
          ck.error(ins[conn.port], "node '" + r.id + "' (" + c.name + ") is a source: its input '" +
                                       conn.port + "' must be a back edge (back_edge: true)");
    } else if (forward > 0 && triggers != 1 && connected.size() == mentioned.size()) {
      ck.error(r.node, "node '" + r.id +
                           "': exactly one connected input must have sync 'trigger', found " +
                           std::to_string(triggers));
    }
  }

  // ---- cycles and order (Kahn); nodes left over sit on a cycle.
  const int n = static_cast<int>(raw.size());
  std::vector<std::vector<int>> consumers(n);
  std::vector<int> indeg(n, 0);
  for (int i = 0; i < n; ++i)
    for (const auto& conn : raw[i].planned.inputs)
      if (!conn.back_edge) consumers[conn.from_node].push_back(i), ++indeg[i];
  std::vector<int> order, ready;
  for (int i = 0; i < n; ++i)
    if (indeg[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    std::sort(ready.begin(), ready.end(), std::greater<int>());  // file order among ready nodes
    const int i = ready.back();
    ready.pop_back();
    order.push_back(i);
    for (int j : consumers[i])
      if (--indeg[j] == 0) ready.push_back(j);
  }
  if (static_cast<int>(order.size()) != n) {
    std::string cyc;
    for (int i = 0; i < n; ++i)
      if (indeg[i] > 0) cyc += (cyc.empty() ? "" : ", ") + raw[i].id;
    for (int i = 0; i < n; ++i)
      if (indeg[i] > 0) {
        ck.error(raw[i].node, "the graph has a cycle through nodes: " + cyc +
                                  " (a loop needs one input declared back_edge: true)");
        break;
      }
  }
  bool has_source = false;
  for (const auto& r : raw) has_source |= r.cls && r.cls->contract.is_source();
  if (!raw.empty() && !has_source && diagnostics->size() == errors_before)
    ck.error(nodes,
             "the graph has no source node (a node without inputs, e.g. plugin: source_video)");

  if (diagnostics->size() != errors_before) return false;
  std::vector<int> new_index(n);
  for (int k = 0; k < n; ++k) new_index[order[k]] = k;
  for (int k = 0; k < n; ++k) {
    PlannedNode p = raw[order[k]].planned;
    for (auto& conn : p.inputs) conn.from_node = new_index[conn.from_node];
    g.nodes.push_back(std::move(p));
  }
  *graph = std::move(g);
  return true;
}

bool ParseNodeParams(const NodeContract& contract, const std::string& node_id,
                     const std::string& yaml_text, const std::string& source,
                     const std::map<std::string, std::string>& variables,
                     const std::string& base_dir, Params* params,
                     std::vector<Diagnostic>* diagnostics) {
  Checker ck(source, diagnostics);
  const size_t errors_before = diagnostics->size();
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    ck.error(e.mark, "YAML syntax error: " + e.msg);
    return false;
  }
  check_duplicate_keys(root, ck);
  auto text_of = [&](const YAML::Node& n, const std::string& what, std::string* out) -> bool {
    if (!n.IsScalar()) {
      ck.error(n, what + " must be a scalar");
      return false;
    }
    std::string err;
    if (!substitute(scalar_text(n), variables, out, &err)) {
      ck.error(n, what + ": " + err);
      return false;
    }
    return true;
  };
  // An empty snippet is no parameters at all: every default (a missing key of a const node is
  // undefined, which ReadParams reads as "no params block").
  const YAML::Node& const_root = root;
  ReadParams(contract, node_id, root.IsNull() ? const_root["none"] : root, base_dir, text_of, ck,
             params);
  return diagnostics->size() == errors_before;
}

}  // namespace trailscope::host
