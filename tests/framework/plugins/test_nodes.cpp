// A well-formed plugin with node classes that the framework tests drive: a synthetic frame source,
// a seeded random estimator, a counter, a deliberately slow node, and one that throws on request.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <chrono>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <thread>

using namespace trailscope;

namespace {

// Emits `frames` grey-gradient frames of size width x height at `fps`, no files needed.
class SyntheticSource : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "synthetic_source";
    c.doc = "test frames without files";
    c.output<Frame>("frames", "frames");
    c.param_int("frames", 20, 0, {}, "how many");
    c.param_double("fps", 50, 1, 1000, "rate");
    c.param_int("width", 64, 16, 4096, "width");
    c.param_int("height", 48, 16, 4096, "height");
    c.param_int("fail_at", -1, -1, {}, "return an error at this frame (-1 never)");
    c.param_int("jump_at", -1, -1, {}, "from this frame on, times are 1e6 s later (-1 never)");
    return c;
  }
  Status configure(const Params& p, NodeContext& ctx) override {
    n_ = p.get_int("frames"), fps_ = p.get_double("fps"), fail_at_ = p.get_int("fail_at");
    jump_at_ = p.get_int("jump_at");
    w_ = static_cast<int>(p.get_int("width")), h_ = static_cast<int>(p.get_int("height"));
    ctx.set_expected_frames(n_);
    return Status::Ok();
  }
  Status process(Inputs&, Outputs& out) override {
    if (i_ >= n_) return Status::EndOfStream();
    if (i_ == fail_at_) return Status::Error("synthetic failure at frame " + std::to_string(i_));
    auto f = std::make_shared<Frame>();
    f->seq = i_, f->t_ns = static_cast<int64_t>(i_ * 1e9 / fps_);
    if (jump_at_ >= 0 && i_ >= jump_at_) f->t_ns += static_cast<int64_t>(1e15);  // 1e6 s
    f->grey = cv::Mat(h_, w_, CV_8U, cv::Scalar(static_cast<int>(i_ % 256)));
    cv::cvtColor(f->grey, f->bgr, cv::COLOR_GRAY2BGR);
    out.emit("frames", f);
    ++i_;
    return Status::Ok();
  }

 private:
  int64_t n_ = 0, i_ = 0, fail_at_ = -1, jump_at_ = -1;
  double fps_ = 50;
  int w_ = 64, h_ = 48;
};

// A TrailEstimate whose numbers come from the node's seed: replay must reproduce them exactly.
class RandomEstimator : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "random_estimator";
    c.doc = "seeded random trail estimates";
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.output<TrailEstimate>("trail", "estimate");
    c.output<CameraPose>("poses", "a pose per frame");
    return c;
  }
  Status configure(const Params&, NodeContext& ctx) override {
    rng_.seed(ctx.seed());
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    auto f = in.get<Frame>("frames");
    std::uniform_real_distribution<double> u(0, 1);
    auto t = std::make_shared<TrailEstimate>();
    t->seq = f->seq, t->t_ns = f->t_ns;
    t->image_size = f->bgr.size();
    t->field = cv::Mat(60, 80, CV_32F);
    for (int i = 0; i < 80 * 60; ++i) t->field.at<float>(i) = static_cast<float>(u(rng_));
    t->region = cv::Mat::zeros(60, 80, CV_8U);
    const int x = static_cast<int>(u(rng_) * 70), y = static_cast<int>(u(rng_) * 50);
    t->region(cv::Rect(x, y, 10, 10)).setTo(255);
    t->valid = true;
    t->centroid = {x * f->bgr.cols / 80.0, y * f->bgr.rows / 60.0};
    t->bbox = {t->centroid.x, t->centroid.y, 10.0, 10.0};
    t->peak = u(rng_);
    out.emit("trail", t);
    auto p = std::make_shared<CameraPose>();
    p->seq = f->seq, p->t_ns = f->t_ns, p->tracking = TrackingState::kOk;
    p->T_world_cam.t = Eigen::Vector3d(u(rng_), u(rng_), u(rng_));
    out.emit("poses", p);
    return Status::Ok();
  }

 private:
  std::mt19937_64 rng_;
};

// Counts the frames it sees, and sleeps `sleep_ms` in each call; `slow` marks it for its own
// thread.
template <bool kSlow>
class Sleeper : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = kSlow ? "slow_node" : "fast_node";
    c.doc = "sleeps and counts";
    c.slow = kSlow;
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.output<Frame>("seen", "each frame it processed");
    c.param_double("sleep_ms", kSlow ? 60 : 0, 0, 10000, "sleep per call");
    return c;
  }
  Status configure(const Params& p, NodeContext&) override {
    sleep_ms_ = p.get_double("sleep_ms");
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    if (sleep_ms_ > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
    auto f = in.get<Frame>("frames");
    auto copy = std::make_shared<Frame>(*f);
    out.emit("seen", copy);
    return Status::Ok();
  }

 private:
  double sleep_ms_ = 0;
};

// Runs on every frame and takes another node's output for the same frame (`exact`); passes the
// frame on as `joined` only when that packet was there, so a counter downstream sees how many
// frames the join found complete.
template <bool kSlow>
class Joiner : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = kSlow ? "slow_joiner" : "joiner";
    c.slow = kSlow;
    c.doc = "joins frames with another node's packet for the same frame";
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.input<Frame>("seen", "the other node's packet for the frame", SyncPolicy::kExact, false);
    c.output<Frame>("joined", "each frame whose `seen` packet was there");
    return c;
  }
  Status configure(const Params&, NodeContext&) override { return Status::Ok(); }
  Status process(Inputs& in, Outputs& out) override {
    auto f = in.get<Frame>("frames");
    auto seen = in.get<Frame>("seen");
    if (!seen) return Status::Ok();
    if (seen->seq != f->seq) return Status::Error("exact input from another frame");
    out.emit("joined", std::make_shared<Frame>(*f));
    return Status::Ok();
  }
};

// Throws (or returns an error) where told to.
class Thrower : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "thrower";
    c.doc = "fails on request";
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.output<Frame>("frames_out", "passes frames on when it does not fail");
    c.param_enum("when", "never",
                 {"never", "configure", "process", "process_status", "configure_segv",
                  "process_segv", "process_abort", "process_hang"},
                 "where to fail (the _segv, _abort and _hang kinds crash or hang the process)");
    c.param_int("every", 2, 1, {}, "in process: fail on frames with seq % every == 1");
    c.param_int("from", 0, 0, {}, "in process: fail on frame `from` and after (when > 0)");
    return c;
  }
  Status configure(const Params& p, NodeContext&) override {
    when_ = p.get_string("when"), every_ = p.get_int("every"), from_ = p.get_int("from");
    if (when_ == "configure") throw std::runtime_error("deliberate configure failure");
    if (when_ == "configure_segv") crash();
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    auto f = in.get<Frame>("frames");
    if (from_ > 0 ? f->seq >= from_ : f->seq % every_ == 1 % every_) {
      if (when_ == "process") throw std::runtime_error("deliberate process failure");
      if (when_ == "process_status") return Status::Error("deliberate process error status");
      if (when_ == "process_segv") crash();
      if (when_ == "process_abort") std::abort();
      if (when_ == "process_hang")
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    out.emit("frames_out", std::make_shared<Frame>(*f));
    return Status::Ok();
  }

 private:
  static void crash() {
    volatile int* volatile null = nullptr;  // volatile both: the write is done, and faults
    *null = 1;
  }
  std::string when_;
  int64_t every_ = 2, from_ = 0;
};

// A source fed back by a back edge (issue 21): checks in process() what the back edge delivers
// and fails the run when it is not what conventions.md promises: in replay the packet of the
// previous frame (none on frame 0), in realtime the latest, never older than one seen before.
// Emits frames whose grey level counts the echoes received, so a loop is observable downstream.
class FeedbackSource : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "feedback_source";
    c.doc = "a source with a back-edge input";
    c.input<Frame>("echo", "a downstream node's packet, through a back edge", SyncPolicy::kExact,
                   false);
    c.output<Frame>("frames", "frames");
    c.param_int("frames", 20, 0, {}, "how many");
    c.param_double("fps", 50, 1, 1000, "rate");
    c.param_bool("expect_echo", true, "replay: every frame after the first gets one");
    return c;
  }
  Status configure(const Params& p, NodeContext& ctx) override {
    n_ = p.get_int("frames"), fps_ = p.get_double("fps"), realtime_ = ctx.realtime();
    expect_ = p.get_bool("expect_echo");
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    if (i_ >= n_) return Status::EndOfStream();
    auto echo = in.get<Frame>("echo");
    if (i_ == 0 && echo) return Status::Error("an echo on frame 0");
    if (echo) {
      if (!realtime_ && echo->seq != i_ - 1)
        return Status::Error("frame " + std::to_string(i_) + " got the echo of frame " +
                             std::to_string(echo->seq));
      if (realtime_ && (echo->seq >= i_ || echo->seq < last_echo_))
        return Status::Error("frame " + std::to_string(i_) + " got the echo of frame " +
                             std::to_string(echo->seq) + " after " + std::to_string(last_echo_));
      last_echo_ = echo->seq;
      ++echoes_;
    } else if (!realtime_ && expect_ && i_ > 0) {
      return Status::Error("frame " + std::to_string(i_) + " got no echo");
    }
    auto f = std::make_shared<Frame>();
    f->seq = i_, f->t_ns = static_cast<int64_t>(i_ * 1e9 / fps_);
    f->grey = cv::Mat(16, 16, CV_8U, cv::Scalar(static_cast<int>(echoes_ % 256)));
    cv::cvtColor(f->grey, f->bgr, cv::COLOR_GRAY2BGR);
    out.emit("frames", f);
    ++i_;
    return Status::Ok();
  }

 private:
  int64_t n_ = 0, i_ = 0, echoes_ = 0, last_echo_ = -1;
  double fps_ = 50;
  bool realtime_ = false, expect_ = true;
};

// A depth source that breaks its role from frame `break_at` on: its keyframes come without a
// camera, which --check-packets must name (issue 17 item 2).
class CameralessKeyframes : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "cameraless_keyframes";
    c.doc = "keyframes that lose their camera at break_at";
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.output<Keyframe>("keyframes", "a keyframe a frame");
    c.param_int("break_at", 3, 0, {}, "first frame whose keyframe has no camera");
    return c;
  }
  Status configure(const Params& p, NodeContext&) override {
    break_at_ = p.get_int("break_at");
    return Status::Ok();
  }
  Status process(Inputs& in, Outputs& out) override {
    auto f = in.get<Frame>("frames");
    auto k = std::make_shared<Keyframe>();
    k->id = f->seq, k->final = true;
    k->idepth = cv::Mat(f->grey.size(), CV_32F, cv::Scalar(0.5));
    if (f->seq < break_at_) {
      auto camera = std::make_shared<CameraModel>();
      camera->width = f->grey.cols, camera->height = f->grey.rows;
      camera->fx = camera->fy = f->grey.cols, camera->cx = f->grey.cols / 2.0,
      camera->cy = f->grey.rows / 2.0;
      k->camera = camera;
    }
    out.emit("keyframes", k);
    return Status::Ok();
  }

 private:
  int64_t break_at_ = 3;
};

}  // namespace

TRAILSCOPE_PLUGIN_WITH_INFO("test_nodes", "1.2.3", "nodes for the framework tests", "MIT",
                            TRAILSCOPE_NODE_CLASS(SyntheticSource),
                            TRAILSCOPE_NODE_CLASS(RandomEstimator),
                            TRAILSCOPE_NODE_CLASS(Sleeper<true>),
                            TRAILSCOPE_NODE_CLASS(Sleeper<false>),
                            TRAILSCOPE_NODE_CLASS(Joiner<false>),
                            TRAILSCOPE_NODE_CLASS(Joiner<true>), TRAILSCOPE_NODE_CLASS(Thrower),
                            TRAILSCOPE_NODE_CLASS(FeedbackSource),
                            TRAILSCOPE_NODE_CLASS(CameralessKeyframes))
