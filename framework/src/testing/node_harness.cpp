#include <trailscope/host/framework_access.h>
#include <trailscope/host/graph.h>
#include <trailscope/host/packet_check.h>
#include <trailscope/host/registry.h>
#include <trailscope/host/runner.h>
#include <trailscope/host/sync_policy.h>
#include <trailscope/testing/node_harness.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <tuple>

namespace trailscope::testing {

using host::FrameworkAccess;

namespace {

// What the harness offers the node: a graph's context without a graph.
class HarnessContext final : public NodeContext {
 public:
  explicit HarnessContext(NodeHarness::Impl* impl) : impl_(impl) {}
  const std::string& node_id() const override;
  uint64_t seed() const override;
  std::shared_ptr<const CameraModel> camera() const override;
  bool realtime() const override;
  std::string variable(const std::string& name) const override;
  void log(LogLevel level, const std::string& message) override;
  void emit_async(const std::string& port, std::shared_ptr<Packet> packet) override;
  void set_expected_frames(int64_t n) override;
  std::map<std::string, double> frame_timings(int64_t seq) const override;

 private:
  NodeHarness::Impl* impl_;
};

}  // namespace

struct NodeHarness::Impl {
  // Declared first, destroyed last: a plugin's nodes must go before the registry that loaded them
  // (plugins themselves are never closed).
  std::unique_ptr<host::PluginRegistry> registry;
  NodeContract contract;
  std::function<Node*()> create;
  std::function<void(Node*)> destroy;
  std::string id;
  uint64_t graph_seed = 0;
  std::shared_ptr<const CameraModel> camera;
  std::map<std::string, std::string> variables = {
      {"input", ""}, {"camera", ""}, {"output", ""}, {"graph_dir", ""}};
  bool realtime = false;
  std::map<std::string, InputSpec> specs;  // the contract's inputs with the test's overrides
  std::map<std::string, std::deque<PacketPtr>> buffers;
  std::set<std::string> back_edges;
  Node* node = nullptr;
  std::unique_ptr<HarnessContext> context;
  bool configured = false;
  int64_t last_seq = -1, calls = 0, dropped = 0, expected_frames = 0;
  Inputs last_inputs;
  std::vector<EmittedPacket> emitted;
  host::PacketChecker checker;
  bool check_packets = true;
  std::vector<LogLine> logs;
  std::map<int64_t, double> timings;  // seq -> ms spent in the node
  std::mutex outbox_mutex;
  std::vector<std::pair<std::string, std::shared_ptr<Packet>>> outbox;  // emit_async

  ~Impl() {
    if (node) destroy(node);
  }

  const InputSpec* TriggerSpec() const {
    for (const auto& [port, spec] : specs)
      if (spec.sync == SyncPolicy::kTrigger) return &spec;
    return nullptr;
  }

  // Collects what the node produced, checked against the contract as the runner routes it (the
  // runner logs and drops a stray packet; a test fails on it).
  Status Collect(std::vector<std::pair<std::string, std::shared_ptr<Packet>>>* out, int64_t seq) {
    Status st;
    for (auto& [port, packet] : *out) {
      if (!packet) continue;
      const OutputSpec* spec = contract.find_output(port);
      if (!spec || spec->type_key != packet->type_key()) {
        if (st.ok())
          st = Status::Error("node '" + id + "' emitted " + packet->type_key() + " on port '" +
                             port + "', which its contract does not declare with that type");
        continue;
      }
      // The runner's --check-packets, always on here: a node test fails on a packet its
      // consumers could not use (the packet is still collected, for the test to look at).
      if (check_packets)
        if (const std::string broken = checker.Check(*packet); !broken.empty() && st.ok())
          st = Status::Error(host::PacketCheckMessage(id, contract.name, port, *packet, broken));
      packet->available_seq = seq;
      emitted.push_back({port, packet, seq});
    }
    out->clear();
    return st;
  }

  Status DrainOutbox(int64_t seq) {
    std::vector<std::pair<std::string, std::shared_ptr<Packet>>> items;
    {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      items.swap(outbox);
    }
    return Collect(&items, seq);
  }

  Status Call(Inputs& in, int64_t seq) {
    Outputs out;
    const auto t0 = std::chrono::steady_clock::now();
    Status st = host::Guarded([&] { return node->process(in, out); });
    timings[seq] +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++calls;
    last_inputs = in;
    // A failed call's emissions are dropped, as the runner drops them (on_error: skip).
    if (!st.ok() && !st.end_of_stream()) return st;
    FrameworkAccess::StampFromTrigger(&out, in);
    if (Status c = Collect(&FrameworkAccess::Emitted(&out), seq); !c.ok()) return c;
    return st;
  }
};

namespace {

const std::string& HarnessContext::node_id() const { return impl_->id; }
uint64_t HarnessContext::seed() const { return host::node_seed(impl_->graph_seed, impl_->id); }
std::shared_ptr<const CameraModel> HarnessContext::camera() const { return impl_->camera; }
bool HarnessContext::realtime() const { return impl_->realtime; }
std::string HarnessContext::variable(const std::string& name) const {
  auto it = impl_->variables.find(name);
  return it == impl_->variables.end() ? std::string() : it->second;
}
void HarnessContext::log(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(impl_->outbox_mutex);  // workers may log too
  impl_->logs.push_back({level, message});
}
void HarnessContext::emit_async(const std::string& port, std::shared_ptr<Packet> packet) {
  std::lock_guard<std::mutex> lock(impl_->outbox_mutex);
  impl_->outbox.emplace_back(port, std::move(packet));
}
void HarnessContext::set_expected_frames(int64_t n) { impl_->expected_frames = n; }
std::map<std::string, double> HarnessContext::frame_timings(int64_t seq) const {
  auto it = impl_->timings.find(seq);
  if (it == impl_->timings.end()) return {};
  return {{impl_->id, it->second}};
}

}  // namespace

NodeHarness::NodeHarness(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NodeHarness::NodeHarness(NodeHarness&&) noexcept = default;
NodeHarness& NodeHarness::operator=(NodeHarness&&) noexcept = default;
NodeHarness::~NodeHarness() = default;

NodeHarness NodeHarness::FromFactory(NodeContract contract, std::function<Node*()> create,
                                     std::function<void(Node*)> destroy,
                                     const std::string& node_id) {
  if (std::string problem = contract.check(); !problem.empty())
    throw std::runtime_error("contract of node class '" + contract.name + "': " + problem);
  auto impl = std::make_unique<Impl>();
  impl->id = node_id.empty() ? contract.name : node_id;
  for (const auto& spec : contract.inputs) impl->specs[spec.name] = spec;
  if (contract.is_source())
    for (const auto& spec : contract.inputs) impl->back_edges.insert(spec.name);
  impl->contract = std::move(contract);
  impl->create = std::move(create);
  impl->destroy = std::move(destroy);
  return NodeHarness(std::move(impl));
}

NodeHarness NodeHarness::FromPlugin(const std::string& path, const std::string& node_class,
                                    const std::string& node_id) {
  auto registry = std::make_unique<host::PluginRegistry>(std::vector<std::string>{});
  std::string error;
  const host::PluginInfo* plugin = registry->load_file(path, &error);
  if (!plugin) throw std::runtime_error(error);
  const host::NodeClassInfo* cls = nullptr;
  if (node_class.empty() && plugin->classes.size() == 1) cls = &plugin->classes[0];
  if (!node_class.empty()) cls = plugin->find_class(node_class);
  if (!cls) {
    std::string list;
    for (const auto& c : plugin->classes) list += (list.empty() ? "" : ", ") + c.contract.name;
    throw std::runtime_error("plugin " + path + " has no node class '" + node_class +
                             "' (it has: " + list + ")");
  }
  NodeHarness h = FromFactory(
      cls->contract,
      [cls]() -> Node* {
        std::string err;
        Node* n = cls->create(&err);
        if (!n) throw std::runtime_error(err);
        return n;
      },
      cls->destroy, node_id);
  h.impl_->registry = std::move(registry);
  return h;
}

const NodeContract& NodeHarness::contract() const { return impl_->contract; }
const std::string& NodeHarness::node_id() const { return impl_->id; }
void NodeHarness::SetGraphSeed(uint64_t graph_seed) { impl_->graph_seed = graph_seed; }
void NodeHarness::SetCamera(std::shared_ptr<const CameraModel> camera) {
  impl_->camera = std::move(camera);
}
void NodeHarness::SetVariable(const std::string& name, const std::string& value) {
  impl_->variables[name] = value;
}
void NodeHarness::SetRealtime(bool realtime) { impl_->realtime = realtime; }

InputSpec& NodeHarness::Input(const std::string& port) {
  auto it = impl_->specs.find(port);
  if (it == impl_->specs.end())
    throw std::logic_error("node '" + impl_->id + "' (" + impl_->contract.name +
                           ") has no input port '" + port + "'");
  return it->second;
}

void NodeHarness::SetBackEdge(const std::string& port) {
  if (Input(port).sync == SyncPolicy::kTrigger)
    throw std::logic_error("input '" + port + "' is the node's trigger and cannot be a back edge");
  impl_->back_edges.insert(port);
}

Status NodeHarness::Configure(const std::string& params_yaml) {
  Impl& m = *impl_;
  if (m.configured) return Status::Error("the harness configures its node once");
  Params params;
  std::vector<host::Diagnostic> diagnostics;
  const std::string base_dir = m.variables["graph_dir"].empty()
                                   ? std::filesystem::current_path().string()
                                   : m.variables["graph_dir"];
  if (!host::ParseNodeParams(m.contract, m.id, params_yaml, "params", m.variables, base_dir,
                             &params, &diagnostics)) {
    std::string message;
    for (const auto& d : diagnostics) message += (message.empty() ? "" : "\n") + d.str();
    return Status::Error(message);
  }
  int triggers = 0;
  for (const auto& [port, spec] : m.specs) triggers += spec.sync == SyncPolicy::kTrigger;
  if (triggers > 1) return Status::Error("more than one input has sync 'trigger'");
  Status st = host::Guarded([&] {
    m.node = m.create();
    return Status::Ok();
  });
  if (!st.ok()) return st;
  m.context = std::make_unique<HarnessContext>(&m);
  st = host::Guarded([&] { return m.node->configure(params, *m.context); });
  if (!st.ok()) return Status::Error("configure failed: " + st.message());
  m.configured = true;
  return st;
}

Status NodeHarness::Push(const std::string& port, PacketPtr packet) {
  Impl& m = *impl_;
  if (!m.configured) return Status::Error("Push before a successful Configure");
  auto it = m.specs.find(port);
  if (it == m.specs.end())
    return Status::Error("node '" + m.id + "' (" + m.contract.name + ") has no input port '" +
                         port + "'");
  const InputSpec& spec = it->second;
  if (!packet) return Status::Error("a null packet pushed to '" + port + "'");
  if (spec.type_key != packet->type_key())
    return Status::Error("input '" + port + "' takes " + spec.type_key + ", not " +
                         packet->type_key());
  std::deque<PacketPtr>& buffer = m.buffers[port];
  const bool back_edge = m.back_edges.count(port) != 0;
  m.dropped += host::BufferPacket(spec, back_edge, 0, packet, &buffer);
  if (back_edge || spec.sync != SyncPolicy::kTrigger) return Status::Ok();
  // As in replay: what the node's workers emitted since the last frame first, then every pending
  // trigger in order (one, unless the trigger's policy kept more).
  if (Status st = m.DrainOutbox(m.last_seq); !st.ok()) return st;
  Status st;
  while (!buffer.empty()) {
    PacketPtr trig = buffer.front();
    buffer.pop_front();
    Inputs in;
    FrameworkAccess::Reset(&in, trig->seq, trig->t_ns, trig);
    for (const auto& [name, s] : m.specs) {
      Inputs::Slot& slot = FrameworkAccess::Slot(&in, name);
      if (m.back_edges.count(name))
        slot.packet = host::SelectBackEdge(m.buffers[name], trig->seq - 1, m.realtime);
      else
        host::SelectPacket(s, trig->seq, trig->t_ns, trig, &m.buffers[name], &slot);
    }
    m.last_seq = trig->seq;
    st = m.Call(in, trig->seq);
    if (!st.ok()) return st;
  }
  return st;
}

Status NodeHarness::Step() {
  Impl& m = *impl_;
  if (!m.configured) return Status::Error("Step before a successful Configure");
  if (m.TriggerSpec()) return Status::Error("Step is for sources; push to the trigger input");
  if (Status st = m.DrainOutbox(m.last_seq); !st.ok()) return st;
  Inputs in;
  FrameworkAccess::Reset(&in, -1, 0, nullptr);
  for (const auto& [name, s] : m.specs)
    FrameworkAccess::Slot(&in, name).packet =
        host::SelectBackEdge(m.buffers[name], m.last_seq, m.realtime);
  const int64_t seq = m.last_seq + 1;
  Outputs out;
  Status st = host::Guarded([&] { return m.node->process(in, out); });
  ++m.calls;
  m.last_inputs = in;
  if (!st.ok()) return st;
  // A source's frame is the seq of what it emitted (as the runner numbers its rounds).
  int64_t emitted_seq = seq;
  for (const auto& e : FrameworkAccess::Emitted(&out))
    if (e.second) emitted_seq = e.second->seq;
  m.last_seq = emitted_seq;
  return m.Collect(&FrameworkAccess::Emitted(&out), emitted_seq);
}

Status NodeHarness::Finish() {
  Impl& m = *impl_;
  if (!m.configured) return Status::Error("Finish before a successful Configure");
  if (Status st = m.DrainOutbox(m.last_seq); !st.ok()) return st;
  Outputs out;
  Status st = host::Guarded([&] { return m.node->finish(out); });
  if (!st.ok()) return Status::Error("finish failed: " + st.message());
  if (Status c = m.Collect(&FrameworkAccess::Emitted(&out), m.last_seq); !c.ok()) return c;
  // finish() joins the node's workers: what they emitted last is collected too.
  return m.DrainOutbox(m.last_seq);
}

const std::vector<EmittedPacket>& NodeHarness::emitted() const { return impl_->emitted; }
std::vector<PacketPtr> NodeHarness::Emitted(const std::string& port) const {
  std::vector<PacketPtr> out;
  for (const auto& e : impl_->emitted)
    if (e.port == port) out.push_back(e.packet);
  return out;
}
void NodeHarness::ClearEmitted() { impl_->emitted.clear(); }
void NodeHarness::CheckPackets(bool on) { impl_->check_packets = on; }
const Inputs& NodeHarness::last_inputs() const { return impl_->last_inputs; }
const std::vector<LogLine>& NodeHarness::logs() const { return impl_->logs; }
int64_t NodeHarness::dropped() const { return impl_->dropped; }
int64_t NodeHarness::calls() const { return impl_->calls; }

}  // namespace trailscope::testing
