// The node harness (trailscope/testing/node_harness.h): parameters checked as a graph checks them,
// the runner's sync policies (trigger, exact, latest_before with ages and max_age_ms, queue with
// drop), emissions checked against the contract, workers' emissions, and nodes from a .so.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <string>
#include <thread>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

// Emits, per trigger, a Validation whose confidence is the `gain` parameter and whose
// conflict_fraction is the number of packets queued on `queued`; `bad_port: true` emits on a port
// it does not declare; `async: true` emits one Validation from a worker thread joined in finish().
class Probe final : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "probe";
    c.doc = "records what it sees";
    c.input<Frame>("frames", "the trigger", SyncPolicy::kTrigger);
    c.input<Frame>("same", "the frame's twin", SyncPolicy::kExact, false);
    c.input<GroundEstimate>("held", "a slow stream", SyncPolicy::kLatestBefore, false).max_age_ms =
        100;
    InputSpec& q = c.input<Frame>("queued", "a queue", SyncPolicy::kQueue, false);
    q.queue_size = 2;
    c.output<Validation>("out", "what it saw");
    c.param_double("gain", 0.5, 0, 1, "a number in [0, 1]");
    c.param_bool("bad_port", false, "emit on an undeclared port");
    c.param_bool("async", false, "emit once from a worker");
    c.param_int("odd", 1, {}, {}, "must be odd (checked by configure)");
    return c;
  }
  Status configure(const Params& p, NodeContext& ctx) override {
    gain_ = p.get_double("gain"), bad_port_ = p.get_bool("bad_port"), async_ = p.get_bool("async");
    if (p.get_int("odd") % 2 == 0) return Status::Error("parameter 'odd' must be odd");
    ctx_ = &ctx;
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    auto v = std::make_shared<Validation>();
    v->seq = in.seq(), v->t_ns = in.t_ns();
    v->confidence = gain_;
    v->conflict_fraction = static_cast<double>(in.queue<Frame>("queued").size());
    out.emit(bad_port_ ? "nowhere" : "out", v);
    if (async_ && !worker_.joinable())
      worker_ = std::thread([this, seq = in.seq()] {
        auto w = std::make_shared<Validation>();
        w->seq = seq;
        w->confidence = -1;
        ctx_->emit_async("out", w);
      });
    return Status::Ok();
  }
  Status finish(Outputs&) override {
    if (worker_.joinable()) worker_.join();
    return Status::Ok();
  }

 private:
  double gain_ = 0;
  bool bad_port_ = false, async_ = false;
  NodeContext* ctx_ = nullptr;
  std::thread worker_;
};

// Typed ports (port.h) on both sides, and emit's stamping: `mine` is left unstamped, `other` is
// stamped by the node with a frame of its own.
class Typed final : public Node {
 public:
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<GroundEstimate> kGround{"ground"};
  static constexpr OutputPort<Validation> kMine{"mine"};
  static constexpr OutputPort<Validation> kOther{"other"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "typed";
    c.doc = "typed ports";
    c.input(kFrames, "the trigger", SyncPolicy::kTrigger);
    c.input(kGround, "held", SyncPolicy::kLatestBefore, false);
    c.output(kMine, "about the trigger's frame, seq left unset");
    c.output(kOther, "about frame 100");
    return c;
  }
  Status configure(const Params&, NodeContext&) override { return Status::Ok(); }
  Status process(Inputs& in, Outputs& out) override {
    const std::shared_ptr<const Frame> frame = in.get(kFrames);  // typed by the port
    if (!frame) return Status::Error("no frame");
    auto mine = std::make_shared<Validation>();
    mine->confidence = in.get(kGround) ? in.age_ms(kGround) : -1;
    out.emit(kMine, mine);
    auto other = std::make_shared<Validation>();
    other->seq = 100, other->t_ns = 7;
    out.emit(kOther, other);
    return Status::Ok();
  }
};

PacketPtr MakeFrame(int64_t seq, int64_t t_ns) { return NodeHarness::Make<Frame>(seq, t_ns); }

TEST(NodeHarness, TypedPortsAndEmitStampsAnUnsetSeqFromTheTrigger) {
  auto h = NodeHarness::Of<Typed>();
  ASSERT_TRUE(h.Configure().ok());
  // The test side may name the ports by the node's constants too.
  ASSERT_TRUE(h.Push(Typed::kGround, NodeHarness::Make<GroundEstimate>(3, 30 * kMs)).ok());
  ASSERT_TRUE(h.Push(Typed::kFrames, NodeHarness::Make<Frame>(4, 45 * kMs)).ok());
  const auto mine = h.EmittedAs(Typed::kMine);
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0]->seq, 4);
  EXPECT_EQ(mine[0]->t_ns, 45 * kMs);
  EXPECT_DOUBLE_EQ(mine[0]->confidence, 15);  // the typed age_ms of the held input
  const auto other = h.EmittedAs<Validation>("other");
  ASSERT_EQ(other.size(), 1u);
  EXPECT_EQ(other[0]->seq, 100);  // set by the node: left alone
  EXPECT_EQ(other[0]->t_ns, 7);
}

TEST(NodeHarness, ParametersComeFromYamlOverTheDefaults) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure("gain: 0.25").ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0, 0)).ok());
  ASSERT_EQ(h.EmittedAs<Validation>("out").size(), 1u);
  EXPECT_EQ(h.EmittedAs<Validation>("out")[0]->confidence, 0.25);

  auto defaults = NodeHarness::Of<Probe>();
  ASSERT_TRUE(defaults.Configure().ok());
  ASSERT_TRUE(defaults.Push("frames", MakeFrame(0, 0)).ok());
  EXPECT_EQ(defaults.EmittedAs<Validation>("out")[0]->confidence, 0.5);
}

TEST(NodeHarness, ABadParameterIsRejectedWithItsNameAsInAGraph) {
  auto range = NodeHarness::Of<Probe>("p1");
  Status st = range.Configure("gain: 3");
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("params:1:7: error: node 'p1' parameter 'gain' must be in [0, 1]"),
            std::string::npos)
      << st.message();
  auto unknown = NodeHarness::Of<Probe>();
  st = unknown.Configure("gian: 0.1");
  EXPECT_NE(st.message().find("unknown parameter 'gian' (known: gain, bad_port, async, odd)"),
            std::string::npos)
      << st.message();
  auto own = NodeHarness::Of<Probe>();
  st = own.Configure("odd: 2");
  EXPECT_EQ(st.message(), "configure failed: parameter 'odd' must be odd");
  EXPECT_FALSE(own.Push("frames", MakeFrame(0, 0)).ok());  // never configured
}

TEST(NodeHarness, ExactPicksThePacketOfTheTriggersFrameOrNone) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure().ok());
  ASSERT_TRUE(h.Push("same", MakeFrame(0, 0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0, 0)).ok());
  ASSERT_NE(h.last_inputs().get("same"), nullptr);
  EXPECT_EQ(h.last_inputs().get("same")->seq, 0);
  ASSERT_TRUE(h.Push("frames", MakeFrame(1, 33 * kMs)).ok());
  EXPECT_EQ(h.last_inputs().get("same"), nullptr);  // frame 1 has no twin: absent
}

TEST(NodeHarness, LatestBeforeGivesTheAgeAndTurnsStalePacketsAbsent) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure().ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0, 0)).ok());
  EXPECT_EQ(h.last_inputs().get("held"), nullptr);  // none yet
  EXPECT_FALSE(h.last_inputs().stale("held"));
  ASSERT_TRUE(h.Push("held", NodeHarness::Make<GroundEstimate>(1, 10 * kMs)).ok());
  ASSERT_TRUE(h.Push("held", NodeHarness::Make<GroundEstimate>(3, 90 * kMs)).ok());  // future
  ASSERT_TRUE(h.Push("frames", MakeFrame(2, 60 * kMs)).ok());
  ASSERT_NE(h.last_inputs().get("held"), nullptr);
  EXPECT_EQ(h.last_inputs().get("held")->seq, 1);  // the newest at or before the trigger
  EXPECT_DOUBLE_EQ(h.last_inputs().age_ms("held"), 50);
  ASSERT_TRUE(h.Push("frames", MakeFrame(6, 200 * kMs)).ok());
  EXPECT_EQ(h.last_inputs().get("held"), nullptr);  // 110 ms old, max_age_ms 100
  EXPECT_TRUE(h.last_inputs().stale("held"));
  EXPECT_DOUBLE_EQ(h.last_inputs().age_ms("held"), 110);

  auto unlimited = NodeHarness::Of<Probe>();
  unlimited.Input("held").max_age_ms = 0;  // a graph's max_age_ms: 0 override
  ASSERT_TRUE(unlimited.Configure().ok());
  ASSERT_TRUE(unlimited.Push("held", NodeHarness::Make<GroundEstimate>(1, 10 * kMs)).ok());
  ASSERT_TRUE(unlimited.Push("frames", MakeFrame(6, 200 * kMs)).ok());
  EXPECT_NE(unlimited.last_inputs().get("held"), nullptr);
}

TEST(NodeHarness, AQueueHandsOverEverythingAndDropsPerItsPolicy) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure().ok());
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(h.Push("queued", MakeFrame(k, k * kMs)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(3, 3 * kMs)).ok());
  auto q = h.last_inputs().queue<Frame>("queued");
  ASSERT_EQ(q.size(), 2u);  // queue_size 2, drop oldest
  EXPECT_EQ(q[0]->seq, 1);
  EXPECT_EQ(q[1]->seq, 2);
  EXPECT_EQ(h.dropped(), 1);
  ASSERT_TRUE(h.Push("frames", MakeFrame(4, 4 * kMs)).ok());
  EXPECT_TRUE(h.last_inputs().queue<Frame>("queued").empty());  // handed over once

  auto newest = NodeHarness::Of<Probe>();
  newest.Input("queued").drop = DropPolicy::kNewest;
  ASSERT_TRUE(newest.Configure().ok());
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(newest.Push("queued", MakeFrame(k, k * kMs)).ok());
  ASSERT_TRUE(newest.Push("frames", MakeFrame(3, 3 * kMs)).ok());
  q = newest.last_inputs().queue<Frame>("queued");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[1]->seq, 1);  // the newest gave way
  EXPECT_EQ(newest.EmittedAs<Validation>("out")[0]->conflict_fraction, 2);
}

TEST(NodeHarness, ABackEdgeGivesThePreviousFramesPacket) {
  auto h = NodeHarness::Of<Probe>();
  h.SetBackEdge("same");
  EXPECT_THROW(h.SetBackEdge("frames"), std::logic_error);  // never the trigger
  ASSERT_TRUE(h.Configure().ok());
  ASSERT_TRUE(h.Push("same", MakeFrame(0, 0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0, 0)).ok());
  EXPECT_EQ(h.last_inputs().get("same"), nullptr);  // frame 0 has no previous frame
  ASSERT_TRUE(h.Push("frames", MakeFrame(1, 33 * kMs)).ok());
  ASSERT_NE(h.last_inputs().get("same"), nullptr);
  EXPECT_EQ(h.last_inputs().get("same")->seq, 0);
  ASSERT_TRUE(h.Push("frames", MakeFrame(2, 66 * kMs)).ok());
  EXPECT_EQ(h.last_inputs().get("same"), nullptr);  // nothing came back for frame 1

  auto live = NodeHarness::Of<Probe>();  // realtime: the latest, whatever its frame
  live.SetBackEdge("same");
  live.SetRealtime(true);
  ASSERT_TRUE(live.Configure().ok());
  ASSERT_TRUE(live.Push("same", MakeFrame(0, 0)).ok());
  ASSERT_TRUE(live.Push("frames", MakeFrame(5, 165 * kMs)).ok());
  EXPECT_NE(live.last_inputs().get("same"), nullptr);
}

TEST(NodeHarness, WrongTypesAndUndeclaredPortsFailTheCall) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure("bad_port: true").ok());
  Status st = h.Push("held", MakeFrame(0, 0));
  EXPECT_EQ(st.message(), "input 'held' takes trailscope.GroundEstimate/1, not trailscope.Frame/1");
  st = h.Push("frames", MakeFrame(0, 0));
  EXPECT_EQ(st.message(),
            "node 'probe' emitted trailscope.Validation/1 on port 'nowhere', which its contract "
            "does not declare with that type");
  EXPECT_FALSE(h.Push("nope", MakeFrame(0, 0)).ok());
}

TEST(NodeHarness, WorkersEmissionsAreCollectedByFinish) {
  auto h = NodeHarness::Of<Probe>();
  ASSERT_TRUE(h.Configure("async: true").ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0, 0)).ok());
  ASSERT_TRUE(h.Finish().ok());
  auto out = h.EmittedAs<Validation>("out");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1]->confidence, -1);
}

TEST(NodeHarness, BuildsANodeFromAPluginFileAndRunsIt) {
  const std::string so = std::string(TEST_PLUGIN_DIR) + "/libtrailscope_test_nodes.so";
  auto src = NodeHarness::FromPlugin(so, "synthetic_source");
  ASSERT_TRUE(src.Configure("frames: 2\nwidth: 32\nheight: 16").ok());
  EXPECT_TRUE(src.Step().ok());
  EXPECT_TRUE(src.Step().ok());
  EXPECT_TRUE(src.Step().end_of_stream());
  auto frames = src.EmittedAs<Frame>("frames");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1]->seq, 1);
  EXPECT_EQ(frames[1]->grey.cols, 32);

  // A node that throws: the exception comes back as the call's Status, as in a run.
  auto thrower = NodeHarness::FromPlugin(so, "thrower");
  ASSERT_TRUE(thrower.Configure("when: process\nevery: 1").ok());
  Status st = thrower.Push("frames", frames[0]);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind("exception: ", 0), 0u) << st.message();

  // The host's refusals hold for the harness too.
  try {
    NodeHarness::FromPlugin(std::string(TEST_PLUGIN_DIR) + "/broken/libtrailscope_bad_abi.so");
    ADD_FAILURE() << "a plugin of another ABI major was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ABI major"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trailscope
