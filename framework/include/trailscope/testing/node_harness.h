// NodeHarness: a node under test, out of a graph (docs/architecture.md, "Tests"; after MediaPipe's
// CalculatorRunner and GStreamer's GstHarness). It builds the node from a class linked into the
// test or from a plugin .so (loaded and checked as the host loads it), gives it parameters from a
// YAML snippet over its contract's defaults (checked by the graph loader's own code, so a bad value
// gets the message a graph file would), and feeds it timestamped packets through the runner's own
// sync policies (trailscope/host/sync_policy.h: trigger, exact, latest_before with ages and
// max_age_ms, queue with its drop policy). What the node emits, and every Status, is collected.
//
//   auto h = trailscope::testing::NodeHarness::Of<MyNode>();
//   ASSERT_TRUE(h.Configure("threshold: 0.4").ok());
//   h.Push("obstacles", mask);          // buffered per its sync policy
//   ASSERT_TRUE(h.Push("frames", frame).ok());  // the trigger: process() runs now
//   auto trail = h.EmittedAs<TrailEstimate>("trail");
//
// Push a frame's other inputs before its trigger, as the replay scheduler delivers them (every node
// upstream has run on the frame before this one runs). CMake: target_link_libraries(my_test
// PRIVATE trailscope::testing).
#pragma once

#include <trailscope/camera.h>
#include <trailscope/contract.h>
#include <trailscope/node.h>
#include <trailscope/packet.h>
#include <trailscope/status.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace trailscope::testing {

// One packet the node emitted: on which port, and during the call of which frame (the trigger's
// seq; for a source, its own packet's seq; for finish(), the last frame seen).
struct EmittedPacket {
  std::string port;
  PacketPtr packet;
  int64_t during_seq = -1;
};

struct LogLine {
  LogLevel level = LogLevel::kInfo;
  std::string message;
};

class NodeHarness {
 public:
  // A node of class N linked into the test (N has `static NodeContract contract()`, as the
  // TRAILSCOPE_NODE_CLASS macro requires). The node id defaults to the contract's name.
  template <class N>
  static NodeHarness Of(const std::string& node_id = "") {
    return FromFactory(
        N::contract(), [] { return static_cast<Node*>(new N()); }, [](Node* node) { delete node; },
        node_id);
  }
  // A node class of the plugin file `path`, loaded with the host's loader and refused as the host
  // would refuse it (ABI, fingerprint, contract). `node_class` may be empty when the plugin has
  // one class. Throws std::runtime_error with the loader's message.
  static NodeHarness FromPlugin(const std::string& path, const std::string& node_class = "",
                                const std::string& node_id = "");
  static NodeHarness FromFactory(NodeContract contract, std::function<Node*()> create,
                                 std::function<void(Node*)> destroy,
                                 const std::string& node_id = "");

  NodeHarness(NodeHarness&&) noexcept;
  NodeHarness& operator=(NodeHarness&&) noexcept;
  ~NodeHarness();

  const NodeContract& contract() const;
  const std::string& node_id() const;

  // ---- Before Configure: what a graph would give the node.
  // NodeContext::seed() becomes the one a graph with this seed gives a node of this id.
  void SetGraphSeed(uint64_t graph_seed);
  void SetCamera(std::shared_ptr<const CameraModel> camera);
  // A graph variable (input, camera, output, graph_dir); also substituted as ${name} in params.
  void SetVariable(const std::string& name, const std::string& value);
  void SetRealtime(bool realtime);
  // An input as a graph connects it: sync, max_age_ms, queue_size and drop start as the contract
  // declares them and may be overridden here, as a graph file's input keys override them.
  InputSpec& Input(const std::string& port);
  // Connects `port` as a back edge (`back_edge: true` in a graph): a call sees the packet pushed to
  // it for the previous frame (none on frame 0), or in realtime the latest. A source's inputs are
  // back edges from the start (graph validation allows nothing else).
  void SetBackEdge(const std::string& port);

  // Parameters from a YAML mapping over the contract's defaults ("a: 1\nb: fast"), checked as a
  // graph file's `params:` block, then configure(). A bad value fails with the graph loader's
  // message naming the parameter; a node's own refusal comes back as "configure failed: ...".
  Status Configure(const std::string& params_yaml = "");

  // ---- Running.
  // Offers `packet` to input `port`. A non-trigger input buffers it by its sync policy (a back edge
  // keeps it for the frame after its seq) and returns Ok. The trigger input runs process() on it,
  // with every other input picked by its policy; the call's Status comes back (an exception the
  // node throws becomes an error Status, as in a run). A packet of another type than the port's, or
  // an emission on a port the contract does not declare with that type, fails the call.
  Status Push(const std::string& port, PacketPtr packet);
  // The same with a linked node's typed port constant (port.h): a packet of another type does not
  // compile.
  template <class T, class U>
  Status Push(InputPort<T> port, std::shared_ptr<U> packet) {
    static_assert(std::is_same<T, std::remove_const_t<U>>::value,
                  "the packet's type is not the port's");
    return Push(std::string(port.name), std::static_pointer_cast<const Packet>(std::move(packet)));
  }
  // A source (no trigger input): one call of process(), its back edges holding what was pushed to
  // them for the frame it emitted last. EndOfStream when the source is done.
  Status Step();
  // End of stream: finish(), then what the node's workers emitted is collected.
  Status Finish();

  // ---- What came out.
  const std::vector<EmittedPacket>& emitted() const;
  std::vector<PacketPtr> Emitted(const std::string& port) const;
  template <class T>
  std::vector<std::shared_ptr<const T>> EmittedAs(const std::string& port) const {
    std::vector<std::shared_ptr<const T>> out;
    for (const PacketPtr& p : Emitted(port))
      if (std::strcmp(p->type_key(), T::kTypeKey) == 0)
        out.push_back(std::static_pointer_cast<const T>(p));
    return out;
  }
  // What came out on a linked node's typed output port (port.h).
  template <class T>
  std::vector<std::shared_ptr<const T>> EmittedAs(OutputPort<T> port) const {
    return EmittedAs<T>(port.name);
  }
  void ClearEmitted();
  // Every emitted packet is held against its type's invariants, as `trailscope run
  // --check-packets` does (docs/roles.md): a broken one makes Push/Step/Finish return an error
  // naming node, port, packet and invariant (the packet is still collected). On by default; off
  // for a test that looks at such a packet on purpose.
  void CheckPackets(bool on);
  // What the node saw in its last call of process(): ages, staleness and queues per input.
  const Inputs& last_inputs() const;
  const std::vector<LogLine>& logs() const;
  // Packets the inputs' policies dropped (a full queue).
  int64_t dropped() const;
  int64_t calls() const;

  // A packet of type T stamped with a frame's seq and sensor time, to fill in and push.
  template <class T>
  static std::shared_ptr<T> Make(int64_t seq, int64_t t_ns) {
    auto p = std::make_shared<T>();
    p->seq = seq;
    p->t_ns = t_ns;
    return p;
  }

  struct Impl;

 private:
  explicit NodeHarness(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace trailscope::testing
