// trailscope_ros: a graph file run on live ROS topics (README, "ROS"). The graph's source_video
// reads the image topic (format ros_topic), a publish_ros node beside its sink_run publishes the
// results on the topics sink_rosbag writes, the realtime scheduler runs it (slow nodes behind
// latest-only queues; frames that cannot be kept up with are dropped, counted and published on
// /diagnostics), and SIGINT ends it cleanly with summary.json written.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <trailscope/host/graph.h>
#include <trailscope/host/graph_edit.h>
#include <trailscope/host/log.h>
#include <trailscope/host/registry.h>
#include <trailscope/host/runner.h>
#include <trailscope/plugin.h>
#include <trailscope/ros/result_messages.h>
#include <trailscope/ros/topic_input.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;
using namespace trailscope;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

std::atomic<int64_t> g_published{0};  // frames whose results were published

class PublisherSink final : public ros1::MessageSink {
 public:
  PublisherSink(::ros::NodeHandle node, const ros1::ResultMessages& names) {
    using T = ros1::ResultTopics;
    Advertise<geometry_msgs::PolygonStamped>(node, names.Topic(T::kTrailRegion));
    Advertise<geometry_msgs::PoseStamped>(node, names.Topic(T::kTrailDirection));
    Advertise<sensor_msgs::Image>(node, names.Topic(T::kTrailMask));
    Advertise<sensor_msgs::Image>(node, names.Topic(T::kObstacleMask));
    Advertise<geometry_msgs::PoseStamped>(node, names.Topic(T::kCameraPose));
    Advertise<nav_msgs::Path>(node, names.Topic(T::kCameraPath), true);
    Advertise<geometry_msgs::PoseStamped>(node, names.Topic(T::kGroundPlane));
    Advertise<geometry_msgs::Vector3Stamped>(node, names.Topic(T::kGroundAttitude));
    Advertise<sensor_msgs::PointCloud2>(node, names.Topic(T::kKeyframeCloud));
    Advertise<diagnostic_msgs::DiagnosticArray>(node, names.Topic(T::kStatus));
    Advertise<tf2_msgs::TFMessage>(node, T::kTf);
  }
  void Put(const std::string& t, const geometry_msgs::PolygonStamped& m) override { P(t, m); }
  void Put(const std::string& t, const geometry_msgs::PoseStamped& m) override { P(t, m); }
  void Put(const std::string& t, const geometry_msgs::Vector3Stamped& m) override { P(t, m); }
  void Put(const std::string& t, const nav_msgs::Path& m) override { P(t, m); }
  void Put(const std::string& t, const sensor_msgs::Image& m) override { P(t, m); }
  void Put(const std::string& t, const sensor_msgs::PointCloud2& m) override { P(t, m); }
  void Put(const std::string& t, const diagnostic_msgs::DiagnosticArray& m) override { P(t, m); }
  void Put(const std::string& t, const tf2_msgs::TFMessage& m) override { P(t, m); }

 private:
  template <class M>
  void Advertise(::ros::NodeHandle& node, const std::string& topic, bool latch = false) {
    publishers_[topic] = node.advertise<M>(topic, 10, latch);
  }
  template <class M>
  void P(const std::string& topic, const M& m) {
    auto it = publishers_.find(topic);
    if (it != publishers_.end()) it->second.publish(m);
  }
  std::map<std::string, ::ros::Publisher> publishers_;
};

// The node that publishes: the same inputs as sink_run (ros1::DeclareResultInputs).
::ros::NodeHandle* g_node = nullptr;

class PublishRos final : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "publish_ros";
    c.doc = "Publishes the results on ROS topics (trailscope_ros adds it beside sink_run)";
    ros1::DeclareResultInputs(&c);
    c.param_string("prefix", "trailscope", "namespace of the topics (relative: the node's)");
    c.param_double("path_period_s", 1.0, 0.0, {},
                   "publish the camera path at most this often, at keyframes, and at the end");
    return c;
  }
  Status configure(const Params& p, NodeContext&) override {
    messages_ = std::make_unique<ros1::ResultMessages>(p.get_string("prefix"),
                                                       p.get_double("path_period_s"));
    sink_ = std::make_unique<PublisherSink>(*g_node, *messages_);
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs&) override {
    messages_->Frame(in, sink_.get());
    ++g_published;
    return Status::Ok();
  }
  Status finish(Outputs&) override {
    messages_->Finish(sink_.get());
    return Status::Ok();
  }

 private:
  std::unique_ptr<ros1::ResultMessages> messages_;
  std::unique_ptr<PublisherSink> sink_;
};

diagnostic_msgs::DiagnosticArray Drops(const ros1::TopicInput& input) {
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ::ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = "trailscope: frames", s.hardware_id = "trailscope";
  const int64_t received = input.received(), dropped = input.dropped();
  s.level =
      dropped > 0 ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = std::to_string(dropped) + " of " + std::to_string(received) + " frames dropped";
  for (auto [k, v] : {std::pair<const char*, int64_t>{"received", received},
                      {"dropped", dropped},
                      {"published", g_published.load()}}) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k, kv.value = std::to_string(v);
    s.values.push_back(kv);
  }
  a.status.push_back(s);
  return a;
}

template <class T>
T Param(::ros::NodeHandle& p, const std::string& name, T def) {
  T v;
  return p.getParam(name, v) ? v : def;
}

}  // namespace

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "trailscope", ::ros::init_options::NoSigintHandler);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ::ros::NodeHandle node, priv("~");
  g_node = &node;

  // Parameters (README, "ROS"): ~graph, ~set (a list of "node.param=value"), ~camera, ~output,
  // ~seed, ~plugin_path, ~image (topic, default "image": remap it), ~prefix, ~camera_timeout_s.
  const std::string graph_file = Param<std::string>(priv, "graph", "");
  if (graph_file.empty()) {
    ROS_FATAL("trailscope_ros: set ~graph to a graph file (e.g. configs/paper.yaml)");
    return 2;
  }
  host::GraphOverrides ov;
  std::vector<std::string> sets;
  if (priv.hasParam("set") && !priv.getParam("set", sets)) {
    std::string one;
    if (priv.getParam("set", one) && !one.empty()) sets.push_back(one);
  }
  ov.sets = sets;
  if (std::string c = Param<std::string>(priv, "camera", ""); !c.empty()) ov.camera = c;
  ov.output = Param<std::string>(priv, "output", "trailscope_ros_out");
  if (int seed = Param<int>(priv, "seed", -1); seed >= 0) ov.seed = static_cast<uint64_t>(seed);
  if (std::string pp = Param<std::string>(priv, "plugin_path", ""); !pp.empty())
    ov.plugin_paths.push_back(pp);
  const std::string image = Param<std::string>(priv, "image", "image");
  ros1::TopicInputOptions topic_options;
  topic_options.camera_timeout_s = Param<double>(priv, "camera_timeout_s", 10.0);

  ros1::TopicInput input(node, topic_options, &g_stop);
  host::RegisterSequenceFormat("ros_topic",
                               [&input](const host::SequenceRequest& r, std::string* error) {
                                 return input.Open(r, error);
                               });
  host::PluginRegistry registry({});
  host::register_builtins(&registry);
  host::PluginInfo live;
  live.name = "publish_ros", live.version = "built-in", live.path = "built-in";
  live.fingerprint = host::host_fingerprint();
  live.abi_major = TRAILSCOPE_ABI_MAJOR, live.abi_minor = TRAILSCOPE_ABI_MINOR;
  host::NodeClassInfo publish;
  publish.contract = PublishRos::contract();
  publish.create = [](std::string*) -> Node* { return new PublishRos(); };
  publish.destroy = [](Node* n) { delete n; };
  live.classes.push_back(publish);
  registry.add_builtin(live);

  host::ValidatedGraph graph;
  std::vector<host::Diagnostic> diagnostics;
  if (!host::load_graph(graph_file, ov, &registry, &graph, &diagnostics)) {
    for (const auto& d : diagnostics) ROS_ERROR("%s", d.str().c_str());
    return 2;
  }
  host::PlannedNode* source = nullptr;
  for (auto& n : graph.nodes)
    if (n.node_class == "source_video") source = &n;
  if (!source) {
    ROS_FATAL("trailscope_ros: graph %s has no source_video node to feed from %s",
              graph_file.c_str(), image.c_str());
    return 2;
  }
  source->params.set("path", image);
  source->params.set("format", std::string("ros_topic"));
  Params publish_params;
  publish_params.set("prefix", Param<std::string>(priv, "prefix", "trailscope"));
  std::string err;
  const host::NodeClassInfo* cls = registry.find("publish_ros", &err)->find_class("publish_ros");
  if (!host::AddSinkBeside(&graph, "ros", "publish_ros", cls, publish_params, &err)) {
    ROS_FATAL("trailscope_ros: %s", err.c_str());
    return 2;
  }
  const std::string out_dir = graph.variables["output"];
  std::error_code ec;
  fs::create_directories(out_dir, ec);

  // Callbacks run on their own thread: the source waits on them (camera_info, frames).
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  ::ros::Publisher diagnostics_pub =
      node.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  ::ros::WallTimer timer = node.createWallTimer(
      ::ros::WallDuration(1.0),
      [&](const ::ros::WallTimerEvent&) { diagnostics_pub.publish(Drops(input)); });

  host::RunOptions options;
  options.realtime = true, options.pace_sources = false;
  host::Runner runner(std::move(graph), options);
  if (!runner.configure(&err)) {
    ROS_FATAL("trailscope_ros: %s", err.c_str());
    ::ros::shutdown();
    return 1;
  }
  ROS_INFO("trailscope_ros: running %s on %s; results under %s", graph_file.c_str(),
           node.resolveName(image).c_str(), out_dir.c_str());
  host::RunResult result = runner.run();
  // Frames the live input dropped never entered the graph: the source node's count.
  const int64_t input_drops = input.dropped();
  result.dropped += input_drops;
  for (auto& n : result.nodes)
    if (n.node_class == "source_video") n.dropped += input_drops;
  diagnostics_pub.publish(Drops(input));
  const std::string summary = (fs::path(out_dir) / "summary.json").string();
  if (!host::write_summary(summary, result, &err)) ROS_ERROR("%s", err.c_str());
  ROS_INFO("trailscope_ros: %lld frames received, %lld processed, %lld dropped; %s",
           static_cast<long long>(input.received()), static_cast<long long>(result.frames),
           static_cast<long long>(input_drops), summary.c_str());
  timer.stop();
  spinner.stop();
  ::ros::shutdown();
  if (!result.ok) {
    ROS_ERROR("trailscope_ros: %s", result.error.c_str());
    return 1;
  }
  return 0;
}
