#include <trailscope/host/crash_report.h>
#include <trailscope/host/framework_access.h>
#include <trailscope/host/log.h>
#include <trailscope/host/output_file.h>
#include <trailscope/host/packet_check.h>
#include <trailscope/host/runner.h>
#include <trailscope/host/sync_policy.h>
#include <trailscope/packets.h>
#include <trailscope/records/summary_json.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "builtin/builtins.h"

namespace trailscope::host {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// splitmix64's finaliser, for node_seed below.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// When the node's current process() call began (0: not in one) and on which frame: what the
// watchdog reads.
struct CallClock {
  std::atomic<int64_t> start_ns{0}, seq{-1};
};

// Marks one process() call for the crash report and the watchdog.
class CallMark {
 public:
  CallMark(CallClock* clock, const std::string& who, int64_t seq)
      : activity_("process()", who.c_str(), seq), clock_(clock) {
    clock_->seq = seq;
    clock_->start_ns = now_ns();
  }
  ~CallMark() { clock_->start_ns = 0; }

 private:
  ActivityScope activity_;
  CallClock* clock_;
};

struct Buffer {
  const Connection* conn = nullptr;
  std::deque<PacketPtr>
      packets;  // trigger: pending; exact/latest_before: recent history; queue: FIFO
};

// Realtime pacing never waits longer than this for one frame (a gap in the timestamps).
constexpr double kMaxPaceWaitMs = 2000;

}  // namespace

uint64_t node_seed(uint64_t graph_seed, const std::string& node_id) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the id
  for (unsigned char c : node_id) h = (h ^ c) * 1099511628211ull;
  return mix(graph_seed ^ mix(h));
}

class Context final : public NodeContext {
 public:
  Context(Runner::Impl* impl, int index) : impl_(impl), index_(index) {}
  const std::string& node_id() const override;
  uint64_t seed() const override { return seed_; }
  std::shared_ptr<const CameraModel> camera() const override;
  bool realtime() const override;
  std::string variable(const std::string& name) const override;
  void log(LogLevel level, const std::string& message) override;
  void emit_async(const std::string& port, std::shared_ptr<Packet> packet) override;
  void set_expected_frames(int64_t n) override;
  std::map<std::string, double> frame_timings(int64_t seq) const override;
  bool profiling() const override;
  void record_stage(const std::string& stage, double ms) override;
  void offer_camera(std::shared_ptr<const CameraModel> camera);  // builtin::OfferGraphCamera
  uint64_t seed_ = 0;

 private:
  Runner::Impl* impl_;
  int index_;
};

struct Runner::Impl {
  ValidatedGraph graph;
  RunOptions options;
  std::shared_ptr<const CameraModel> camera;

  struct NodeState {
    PlannedNode* plan = nullptr;
    Node* node = nullptr;
    std::string who;  // who(i), kept for the crash report (crash_report.h)
    std::unique_ptr<CallClock> clock = std::make_unique<CallClock>();
    std::unique_ptr<Context> context;
    std::vector<Buffer> buffers;  // one per connected input
    int trigger_buffer = -1;
    std::vector<double> durations;
    std::vector<double> latencies;  // ms from the frame's arrival to the end of the call
    std::map<std::string, NodeStats::Stage> stages;  // --profile (guarded by timing_mutex)
    int64_t errors = 0, dropped = 0;
    bool failed_once = false;
    // Realtime: every node but the sources runs on its own thread (node_thread) and keeps at most
    // `capacity` pending triggers; the oldest gives way, counted in `dropped`.
    std::thread thread;
    bool busy = false;  // in process() (guarded by graph_mutex)
    int64_t busy_seq = -1;
    size_t capacity = 0;
    PacketChecker checker;    // --check-packets (guarded by graph_mutex, as deliver() is)
    int64_t source_seq = -1;  // sources: the last frame handed to the graph (or dropped)
    bool source_ended = false;
  };
  std::vector<NodeState> nodes;
  // subscribers[(node, port)] -> (consumer node, buffer index)
  std::map<std::pair<int, std::string>, std::vector<std::pair<int, int>>> subscribers;

  std::mutex outbox_mutex;
  std::vector<std::tuple<int, std::string, std::shared_ptr<Packet>>> outbox;  // async emissions

  mutable std::mutex timing_mutex;
  std::map<int64_t, std::map<std::string, double>> timings;  // seq -> node -> ms
  std::map<int64_t, Clock::time_point> arrivals;             // seq -> when the graph got the frame

  // Realtime (threaded): one lock over every buffer, counter and node state the node threads share;
  // process() runs outside it. Lock order: graph_mutex, then outbox_mutex or timing_mutex.
  bool threaded = false;
  std::mutex graph_mutex;
  std::condition_variable graph_cv;
  bool stop_threads = false;
  std::atomic<int64_t> current_seq{-1};
  std::atomic<int64_t> expected_frames{0};
  int64_t frames = 0, keyframes = 0;
  std::string fatal;

  ~Impl() {
    stop_watchdog();
    stop_node_threads();
    for (auto& n : nodes)
      if (n.node) n.plan->cls->destroy(n.node);
  }

  std::string who(int i) const {
    return "node '" + nodes[i].plan->id + "' (" + nodes[i].plan->node_class + ")";
  }

  void record_timing(int i, int64_t seq, double ms) {
    std::lock_guard<std::mutex> lock(timing_mutex);
    nodes[i].durations.push_back(ms);
    timings[seq][nodes[i].plan->id] += ms;
    while (timings.size() > 512) timings.erase(timings.begin());
  }

  void record_arrival(int64_t seq, Clock::time_point t) {
    std::lock_guard<std::mutex> lock(timing_mutex);
    arrivals[seq] = t;
    while (arrivals.size() > 512) arrivals.erase(arrivals.begin());
  }

  // Latency of node i's call on frame seq: from the frame's arrival to now (the node's output).
  void record_latency(int i, int64_t seq) {
    std::lock_guard<std::mutex> lock(timing_mutex);
    auto it = arrivals.find(seq);
    if (it != arrivals.end())
      nodes[i].latencies.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - it->second).count());
  }

  // Stamps and routes what node i produced.
  void deliver(int i, std::vector<std::pair<std::string, std::shared_ptr<Packet>>>& emitted,
               int64_t avail) {
    for (auto& [port, packet] : emitted) {
      if (!packet) continue;
      const OutputSpec* spec = nodes[i].plan->cls->contract.find_output(port);
      if (!spec || spec->type_key != packet->type_key()) {
        host::log_error(who(i) + " emitted " + packet->type_key() + " on port '" + port +
                        "', which its contract does not declare with that type; dropped");
        continue;
      }
      if (options.check_packets) {
        // A packet its consumers cannot use stops the run here, named, instead of being ignored
        // downstream (packet_check.h).
        if (const std::string broken = nodes[i].checker.Check(*packet); !broken.empty()) {
          set_fatal(PacketCheckMessage(nodes[i].plan->id, nodes[i].plan->node_class, port, *packet,
                                       broken));
          continue;
        }
      }
      packet->available_seq = avail;
      if (auto kf = dynamic_cast<const Keyframe*>(packet.get()); kf && kf->revision == 0)
        ++keyframes;
      PacketPtr p = packet;
      auto it = subscribers.find({i, port});
      if (it == subscribers.end()) continue;
      for (auto [k, b] : it->second) {
        Buffer& buf = nodes[k].buffers[b];
        nodes[k].dropped +=
            BufferPacket(buf.conn->spec, buf.conn->back_edge, nodes[k].capacity, p, &buf.packets);
      }
    }
    emitted.clear();
  }

  void drain_outbox(int64_t avail) {
    std::vector<std::tuple<int, std::string, std::shared_ptr<Packet>>> items;
    {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      items.swap(outbox);
    }
    for (auto& [i, port, packet] : items) {
      std::vector<std::pair<std::string, std::shared_ptr<Packet>>> one{{port, packet}};
      deliver(i, one, avail);
    }
  }

  // Fills the non-trigger inputs of node i for a trigger packet.
  void assemble(int i, const PacketPtr& trig, Inputs* in) {
    NodeState& n = nodes[i];
    FrameworkAccess::Reset(in, trig ? trig->seq : -1, trig ? trig->t_ns : 0, trig);
    for (const auto& spec : n.plan->cls->contract.inputs) FrameworkAccess::Slot(in, spec.name);
    for (size_t b = 0; b < n.buffers.size(); ++b) {
      Buffer& buf = n.buffers[b];
      Inputs::Slot& slot = FrameworkAccess::Slot(in, buf.conn->port);
      if (buf.conn->back_edge) {
        slot.packet = back_edge_packet(buf, in->seq() - 1);
        continue;
      }
      SelectPacket(buf.conn->spec, in->seq(), in->t_ns(), trig, &buf.packets, &slot);
    }
  }

  // What a back edge delivers (sync_policy.h).
  PacketPtr back_edge_packet(const Buffer& buf, int64_t previous) const {
    return SelectBackEdge(buf.packets, previous, options.realtime);
  }

  // A source's inputs for its next call: only back edges (graph validation), of the frame it
  // emitted last.
  void assemble_source(int i, Inputs* in) {
    NodeState& n = nodes[i];
    FrameworkAccess::Reset(in, -1, 0, nullptr);
    for (const auto& spec : n.plan->cls->contract.inputs) FrameworkAccess::Slot(in, spec.name);
    for (const Buffer& buf : n.buffers)
      FrameworkAccess::Slot(in, buf.conn->port).packet = back_edge_packet(buf, n.source_seq);
  }

  // Calls process on node i with assembled inputs; false when the run must stop.
  bool call(int i, Inputs& in, int64_t avail) {
    NodeState& n = nodes[i];
    Outputs out;
    const int64_t seq = in.seq() >= 0 ? in.seq() : avail;
    const auto t0 = Clock::now();
    Status st;
    {
      CallMark mark(n.clock.get(), n.who, seq);
      st = Guarded([&] { return n.node->process(in, out); });
    }
    record_timing(i, seq, ms_since(t0));
    if (in.seq() >= 0) record_latency(i, in.seq());
    if (!st.ok() && !st.end_of_stream()) {
      ++n.errors;
      const std::string msg =
          who(i) + " failed at frame " + std::to_string(seq) + ": " + st.message();
      if (n.plan->on_error == OnError::kFail) {
        set_fatal(msg);
        return false;
      }
      if (n.errors <= 5) host::log_warning(msg + " (on_error: skip)");
      if (n.errors == 5) host::log_warning(who(i) + ": further errors are counted, not shown");
      FrameworkAccess::Emitted(&out).clear();
    }
    FrameworkAccess::StampFromTrigger(&out, in);
    deliver(i, FrameworkAccess::Emitted(&out), avail);
    return true;
  }

  bool run_pending(int i, int64_t avail) {
    NodeState& n = nodes[i];
    if (n.trigger_buffer < 0) return true;
    Buffer& tb = n.buffers[n.trigger_buffer];
    while (!tb.packets.empty()) {
      PacketPtr trig = tb.packets.front();
      tb.packets.pop_front();
      Inputs in;
      assemble(i, trig, &in);
      if (!call(i, in, avail)) return false;
    }
    return true;
  }

  // ---- Realtime: a thread per node (architecture.md, "Multi-rate streams"). Branches that do not
  // depend on each other run concurrently; a node waits only for its `exact` inputs, and only until
  // their producer has passed the frame (processed or dropped it). Everything below runs with
  // graph_mutex held, except process().

  // True when node p will never again emit a packet for frame k or earlier: it is not working on
  // one, none waits in its trigger buffer, and what triggers it has passed k too.
  bool passed(int p, int64_t k) const {
    const NodeState& n = nodes[p];
    if (n.plan->is_source()) return n.source_ended || n.source_seq >= k;
    if (n.busy && n.busy_seq <= k) return false;
    if (n.trigger_buffer < 0) return true;
    const Buffer& tb = n.buffers[n.trigger_buffer];
    for (const auto& q : tb.packets)
      if (q->seq <= k) return false;
    return passed(tb.conn->from_node, k);
  }

  // Node i may run on trigger trig once each exact input holds the frame's packet or never will.
  bool ready(int i, const PacketPtr& trig) const {
    const NodeState& n = nodes[i];
    for (const Buffer& buf : n.buffers) {
      if (buf.conn->back_edge || buf.conn->spec.sync != SyncPolicy::kExact) continue;
      bool have = false;
      for (auto it = buf.packets.rbegin(); it != buf.packets.rend() && !have; ++it)
        have = (*it)->seq == trig->seq;
      if (!have && !passed(buf.conn->from_node, trig->seq)) return false;
    }
    return true;
  }

  void node_thread(int i) {
    NodeState& n = nodes[i];
    Buffer& tb = n.buffers[n.trigger_buffer];
    std::unique_lock<std::mutex> lock(graph_mutex);
    for (;;) {
      // FIFO nodes take the oldest pending frame once it is ready. Slow nodes take the newest
      // ready one and drop what is older: behind a slower exact producer (ground_ransac behind
      // depth) the newest frame is one the producer has not reached, and swapping the waiting
      // frame for each newer one would never run at all. Readiness is monotonic in seq (a
      // producer that passed frame k passed every earlier one), so the search stops at the first.
      const bool newest = n.plan->cls->contract.slow;
      auto pick = [&]() -> int {
        if (tb.packets.empty()) return -1;
        if (!newest) return ready(i, tb.packets.front()) ? 0 : -1;
        for (int q = static_cast<int>(tb.packets.size()) - 1; q >= 0; --q)
          if (ready(i, tb.packets[q])) return q;
        return -1;
      };
      int chosen = -1;
      graph_cv.wait(lock, [&] { return stop_threads || (chosen = pick()) >= 0; });
      if (stop_threads) return;
      for (int q = 0; q < chosen; ++q) tb.packets.pop_front(), ++n.dropped;
      PacketPtr trig = tb.packets.front();
      tb.packets.pop_front();
      Inputs in;
      assemble(i, trig, &in);
      n.busy = true, n.busy_seq = trig->seq;
      lock.unlock();
      Outputs out;
      const auto t0 = Clock::now();
      Status st;
      {
        CallMark mark(n.clock.get(), n.who, trig->seq);
        st = Guarded([&] { return n.node->process(in, out); });
      }
      record_timing(i, trig->seq, ms_since(t0));
      record_latency(i, trig->seq);
      lock.lock();
      if (!st.ok() && !st.end_of_stream()) {
        ++n.errors;
        const std::string msg =
            who(i) + " failed at frame " + std::to_string(trig->seq) + ": " + st.message();
        if (n.plan->on_error == OnError::kFail) set_fatal(msg);
        if (n.errors <= 5) host::log_warning(msg + " (on_error: skip)");
        if (n.errors == 5) host::log_warning(who(i) + ": further errors are counted, not shown");
        FrameworkAccess::Emitted(&out).clear();
      }
      FrameworkAccess::StampFromTrigger(&out, in);
      deliver(i, FrameworkAccess::Emitted(&out), current_seq.load());
      n.busy = false;
      graph_cv.notify_all();
    }
  }

  void start_node_threads() {
    threaded = true;
    for (size_t i = 0; i < nodes.size(); ++i) {
      NodeState& n = nodes[i];
      if (n.plan->is_source() || n.trigger_buffer < 0) continue;
      // Slow nodes (mapping, ground segmentation) run on the newest frame they can and drop the
      // older ones: without exact inputs they keep only the newest; with one they hold the frames
      // its producer may still reach (see node_thread). The others keep a bounded queue (the
      // trigger input's queue_size) that absorbs jitter without growing latency forever.
      bool has_exact = false;
      for (const Buffer& b : n.buffers) has_exact |= b.conn->spec.sync == SyncPolicy::kExact;
      n.capacity = n.plan->cls->contract.slow
                       ? (has_exact ? kSyncHistory : 1)
                       : static_cast<size_t>(n.buffers[n.trigger_buffer].conn->spec.queue_size);
      n.thread = std::thread([this, i] { node_thread(static_cast<int>(i)); });
    }
  }

  // Waits until every node thread is idle with nothing pending (or a fatal error), then joins them;
  // what is left runs inline after this.
  void stop_node_threads() {
    if (!threaded) return;
    {
      std::unique_lock<std::mutex> lock(graph_mutex);
      graph_cv.wait(lock, [&] {
        if (fatal_set()) return true;
        for (const auto& n : nodes)
          if (n.busy || (n.trigger_buffer >= 0 && !n.buffers[n.trigger_buffer].packets.empty() &&
                         n.thread.joinable()))
            return false;
        return true;
      });
      stop_threads = true;
    }
    graph_cv.notify_all();
    for (auto& n : nodes)
      if (n.thread.joinable()) n.thread.join();
    threaded = false;
    for (auto& n : nodes) n.capacity = 0;
  }

  // The watchdog (a node's timeout_ms): a call that does not return in time cannot be taken back
  // from the thread it hangs, so the process ends, after the last-words report that names the node
  // and frame and writes the summary (crash_report.h).
  std::thread watchdog;
  std::mutex watchdog_mutex;
  std::condition_variable watchdog_cv;
  bool watchdog_stop = false;

  void start_watchdog() {
    double shortest = 0;
    for (auto& n : nodes)
      if (n.plan->timeout_ms > 0 && (shortest == 0 || n.plan->timeout_ms < shortest))
        shortest = n.plan->timeout_ms;
    if (shortest == 0) return;
    const auto period =
        std::chrono::duration<double, std::milli>(std::min(200.0, std::max(1.0, shortest / 4)));
    watchdog = std::thread([this, period] {
      std::unique_lock<std::mutex> lock(watchdog_mutex);
      while (!watchdog_cv.wait_for(lock, period, [this] { return watchdog_stop; })) {
        const int64_t now = now_ns();
        for (auto& n : nodes) {
          const int64_t start = n.clock->start_ns.load();
          if (n.plan->timeout_ms <= 0 || start == 0 || (now - start) / 1e6 <= n.plan->timeout_ms)
            continue;
          char reason[128];
          std::snprintf(reason, sizeof reason, "watchdog: no return within timeout_ms %g",
                        n.plan->timeout_ms);
          ActivityScope hung("process()", n.who.c_str(), n.clock->seq.load());
          report_fatal(reason, &hung);
          std::_Exit(1);
        }
      }
    });
  }

  void stop_watchdog() {
    if (!watchdog.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(watchdog_mutex);
      watchdog_stop = true;
    }
    watchdog_cv.notify_all();
    watchdog.join();
  }

  // The first fatal error wins; workers and the main thread both report here.
  void set_fatal(const std::string& msg) {
    std::lock_guard<std::mutex> lock(outbox_mutex);
    if (fatal.empty()) fatal = msg;
  }
  bool fatal_set() {
    std::lock_guard<std::mutex> lock(outbox_mutex);
    return !fatal.empty();
  }
};

const std::string& Context::node_id() const { return impl_->nodes[index_].plan->id; }
void Context::offer_camera(std::shared_ptr<const CameraModel> camera) {
  if (!impl_->camera) impl_->camera = std::move(camera);
}
std::shared_ptr<const CameraModel> Context::camera() const { return impl_->camera; }
bool Context::realtime() const { return impl_->options.realtime; }
std::string Context::variable(const std::string& name) const {
  auto it = impl_->graph.variables.find(name);
  return it == impl_->graph.variables.end() ? std::string() : it->second;
}
void Context::log(LogLevel level, const std::string& message) {
  host::log(level, node_id() + ": " + message);
}
void Context::emit_async(const std::string& port, std::shared_ptr<Packet> packet) {
  std::lock_guard<std::mutex> lock(impl_->outbox_mutex);
  impl_->outbox.emplace_back(index_, port, std::move(packet));
}
void Context::set_expected_frames(int64_t n) { impl_->expected_frames = n; }
bool Context::profiling() const { return impl_->options.profile; }
void Context::record_stage(const std::string& stage, double ms) {
  if (!impl_->options.profile) return;
  std::lock_guard<std::mutex> lock(impl_->timing_mutex);
  NodeStats::Stage& s = impl_->nodes[index_].stages[stage];
  ++s.calls;
  s.total_ms += ms;
}
std::map<std::string, double> Context::frame_timings(int64_t seq) const {
  std::lock_guard<std::mutex> lock(impl_->timing_mutex);
  auto it = impl_->timings.find(seq);
  return it == impl_->timings.end() ? std::map<std::string, double>() : it->second;
}

Runner::Runner(ValidatedGraph graph, RunOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->graph = std::move(graph);
  impl_->options = std::move(options);
  // The environment switch puts every run of a test suite under the check, in-process or through
  // the command line, without editing each one (the tests' CTestTestfile sets it).
  const char* check_env = std::getenv("TRAILSCOPE_CHECK_PACKETS");
  if (check_env && std::string(check_env) == "1") impl_->options.check_packets = true;
}
Runner::~Runner() = default;

bool Runner::configure(std::string* error) {
  Impl& m = *impl_;
  if (!m.graph.camera_path.empty()) {
    auto cam = std::make_shared<CameraModel>();
    std::string err;
    if (!load_camera(m.graph.camera_path, cam.get(), &err)) {
      *error = err;
      return false;
    }
    m.camera = cam;
  }
  // Replay pins library threads so results do not depend on scheduling (conventions.md); --threads
  // gives more, to nodes whose parallel loops give the same outputs for every count.
  const int threads = m.options.threads > 0 ? m.options.threads
                      : m.options.realtime  ? static_cast<int>(std::thread::hardware_concurrency())
                                            : 1;
  cv::setNumThreads(std::max(1, threads));
  m.nodes.resize(m.graph.nodes.size());
  for (size_t i = 0; i < m.graph.nodes.size(); ++i) {
    auto& n = m.nodes[i];
    n.plan = &m.graph.nodes[i];
    n.who = m.who(static_cast<int>(i));
    n.context = std::make_unique<Context>(&m, static_cast<int>(i));
    n.context->seed_ = node_seed(m.graph.seed, n.plan->id);
    for (size_t b = 0; b < n.plan->inputs.size(); ++b) {
      const Connection& c = n.plan->inputs[b];
      n.buffers.push_back({&c, {}});
      if (c.spec.sync == SyncPolicy::kTrigger) n.trigger_buffer = static_cast<int>(b);
      m.subscribers[{c.from_node, c.from_port}].emplace_back(static_cast<int>(i),
                                                             static_cast<int>(b));
    }
  }
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    auto& n = m.nodes[i];
    std::string err;
    ActivityScope activity("configure()", n.who.c_str(), -1);
    n.node = n.plan->cls->create(&err);
    if (!n.node) {
      *error = m.who(static_cast<int>(i)) + ": " + err;
      return false;
    }
    const Status st = Guarded([&] { return n.node->configure(n.plan->params, *n.context); });
    if (!st.ok()) {
      *error = m.who(static_cast<int>(i)) + ": configure failed: " + st.message();
      return false;
    }
  }
  return true;
}

RunResult Runner::run() {
  Impl& m = *impl_;
  RunResult result;
  const auto t_start = Clock::now();
  std::vector<int> sources;
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].plan->is_source()) sources.push_back(static_cast<int>(i));
  std::vector<bool> ended(m.nodes.size(), false);
  const bool tty = isatty(2);
  auto last_progress = Clock::now();
  std::optional<int64_t> t0_ns;
  Clock::time_point wall0;
  auto live_t0 = Clock::now();
  int64_t live_frames0 = 0;
  double live_fps = 0;

  if (m.options.realtime) m.start_node_threads();
  bool stop = false;
  int64_t round = 0;
  auto interrupted = [&] { return m.options.stop && m.options.stop->load() != 0; };
  m.start_watchdog();
  while (!stop) {
    if (interrupted()) {
      // Between frames, as at the end of the input: what is in flight (realtime node threads)
      // is still processed and finish() closes every output; the run fails below.
      result.interrupted = m.options.stop->load();
      break;
    }
    {
      std::unique_lock<std::mutex> lock(m.graph_mutex, std::defer_lock);
      if (m.threaded) lock.lock();
      m.drain_outbox(m.current_seq.load() >= 0 ? m.current_seq.load() : 0);
    }
    // One round: every live source produces its next packet(s), then every node in topological
    // order runs on what is pending for it.
    bool any = false;
    for (int s : sources) {
      if (ended[s]) continue;
      auto& n = m.nodes[s];
      Inputs in;
      {
        std::unique_lock<std::mutex> lock(m.graph_mutex, std::defer_lock);
        if (m.threaded) lock.lock();
        m.assemble_source(s, &in);
      }
      Outputs out;
      const auto t0 = Clock::now();
      Status st;
      {
        CallMark mark(n.clock.get(), n.who, m.current_seq.load() + 1);
        st = Guarded([&] { return n.node->process(in, out); });
      }
      const double ms = ms_since(t0);
      if (st.end_of_stream()) {
        ended[s] = true;
        {
          std::lock_guard<std::mutex> lock(m.graph_mutex);
          n.source_ended = true;
        }
        m.graph_cv.notify_all();
        continue;
      }
      if (!st.ok()) {
        m.set_fatal(m.who(s) + ": " + st.message());
        stop = true;
        break;
      }
      any = true;
      int64_t seq = round, t_ns = 0;
      for (auto& e : FrameworkAccess::Emitted(&out))
        if (e.second) seq = e.second->seq, t_ns = e.second->t_ns;
      m.current_seq = seq;
      m.record_timing(s, seq, ms);
      // The frame arrives now; paced, at its due time: the moment its latencies count from.
      Clock::time_point arrival = Clock::now();
      if (m.options.realtime && m.options.pace_sources) {
        // Paced like a camera: wait for the frame's time. A frame read late (decoding a file is
        // not a camera's cost) goes out at once, never dropped here: the nodes that cannot keep
        // up drop it and count it, and the source's latency shows how late the reading was.
        if (!t0_ns) t0_ns = t_ns, wall0 = Clock::now();
        double due_ms = (t_ns - *t0_ns) / 1e6;
        const double now_ms = ms_since(wall0);
        if (due_ms - now_ms > kMaxPaceWaitMs) {
          // A jump in the timestamps (a gap in a recording, a bad time): the pacing clock moves
          // on to it instead of waiting it out.
          char gap[64];
          std::snprintf(gap, sizeof gap, "%.3f", (due_ms - now_ms) / 1000);
          host::log_warning("frame " + std::to_string(seq) + ": its time is " + gap +
                            " s ahead of the realtime clock; pacing skips the gap");
          *t0_ns += static_cast<int64_t>((due_ms - now_ms) * 1e6);
          due_ms = now_ms;
        }
        // Waited in short steps so that a stop signal is not held up by a long frame period.
        for (double wait = due_ms - ms_since(wall0); wait > 0 && !interrupted();
             wait = due_ms - ms_since(wall0))
          std::this_thread::sleep_for(
              std::chrono::duration<double, std::milli>(std::min(wait, 50.0)));
        arrival = wall0 + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double, std::milli>(due_ms));
      }
      m.record_arrival(seq, arrival);
      m.record_latency(s, seq);
      {
        std::unique_lock<std::mutex> lock(m.graph_mutex, std::defer_lock);
        if (m.threaded) lock.lock();
        n.source_seq = seq;
        m.deliver(s, FrameworkAccess::Emitted(&out), seq);
      }
      if (m.threaded) m.graph_cv.notify_all();
    }
    if (stop || !any) break;
    ++round;
    ++m.frames;
    int64_t keyframes_now = 0;
    if (!m.threaded) {
      for (size_t i = 0; i < m.nodes.size() && !stop; ++i)
        if (!m.nodes[i].plan->is_source() && !m.run_pending(static_cast<int>(i), m.current_seq))
          stop = true;
      keyframes_now = m.keyframes;
    } else {
      std::lock_guard<std::mutex> lock(m.graph_mutex);  // node threads count keyframes
      keyframes_now = m.keyframes;
    }
    report_progress(m.frames, keyframes_now);
    if (m.fatal_set()) stop = true;
    if (m.options.progress && tty && ms_since(last_progress) > 250) {
      last_progress = Clock::now();
      const double el = std::chrono::duration<double>(Clock::now() - t_start).count();
      const double fps = el > 0 ? m.frames / el : 0;
      // The live rate: frames per second over the last second or so.
      const double live_s = std::chrono::duration<double>(Clock::now() - live_t0).count();
      if (live_s >= 1.0 || live_fps == 0) {
        live_fps = live_s > 0 ? (m.frames - live_frames0) / live_s : 0;
        if (live_s >= 1.0) live_t0 = Clock::now(), live_frames0 = m.frames;
      }
      const int64_t total = m.expected_frames;
      char buf[200];
      if (total > 0 && fps > 0)
        std::snprintf(buf, sizeof buf,
                      "\r\033[K[trailscope] frame %lld/%lld  %.1f fps (mean %.1f)  ETA %.0f s",
                      static_cast<long long>(m.frames), static_cast<long long>(total), live_fps,
                      fps, std::max(0.0, (total - m.frames) / fps));
      else
        std::snprintf(buf, sizeof buf, "\r\033[K[trailscope] frame %lld  %.1f fps (mean %.1f)",
                      static_cast<long long>(m.frames), live_fps, fps);
      std::fputs(buf, stderr);
      std::fflush(stderr);
    }
  }
  if (m.options.progress && tty) std::fputs("\r\033[K", stderr);
  {
    std::lock_guard<std::mutex> lock(m.graph_mutex);
    for (int s : sources) m.nodes[s].source_ended = true;
  }
  m.graph_cv.notify_all();
  m.stop_node_threads();

  // End of stream: let slow workers finish, route what they made, then finish every node in order
  // so that what a node flushes still reaches the nodes after it. After a fatal error finish still
  // runs, so every output written so far is completed and closed.
  const int64_t last = m.current_seq.load() >= 0 ? m.current_seq.load() : 0;
  for (int pass = 0; pass < 1000; ++pass) {
    m.drain_outbox(last);
    bool pending = false;
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      if (m.nodes[i].plan->is_source()) continue;
      auto& n = m.nodes[i];
      if (n.trigger_buffer >= 0 && !n.buffers[n.trigger_buffer].packets.empty()) pending = true;
      if (!m.fatal_set())
        m.run_pending(static_cast<int>(i), last);
      else if (n.trigger_buffer >= 0)
        n.buffers[n.trigger_buffer].packets.clear();
    }
    if (!pending) {
      std::lock_guard<std::mutex> lock(m.outbox_mutex);
      if (m.outbox.empty()) break;
    }
  }
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    auto& n = m.nodes[i];
    if (!m.fatal_set()) m.run_pending(static_cast<int>(i), last);
    Outputs out;
    ActivityScope activity("finish()", n.who.c_str(), -1);
    const Status st = Guarded([&] { return n.node->finish(out); });
    if (!st.ok()) m.set_fatal(m.who(static_cast<int>(i)) + ": finish failed: " + st.message());
    m.deliver(static_cast<int>(i), FrameworkAccess::Emitted(&out), last);
    m.drain_outbox(last);
  }

  if (result.interrupted)
    m.set_fatal(std::string("interrupted (") +
                (result.interrupted == SIGINT ? "SIGINT" : "SIGTERM") + ") after " +
                std::to_string(m.frames) + " frames");
  m.stop_watchdog();
  result.ok = m.fatal.empty();
  result.error = m.fatal;
  result.frames = m.frames;
  result.keyframes = m.keyframes;
  result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  result.dropped = 0;
  for (auto& n : m.nodes) {
    NodeStats s;
    s.id = n.plan->id, s.node_class = n.plan->node_class;
    s.calls = static_cast<int64_t>(n.durations.size()), s.errors = n.errors, s.dropped = n.dropped;
    result.dropped += n.dropped;
    auto pct = [](const std::vector<double>& d, double p) {
      return d[std::min(d.size() - 1, static_cast<size_t>(p * (d.size() - 1) + 0.5))];
    };
    if (!n.durations.empty()) {
      std::vector<double> d = n.durations;
      std::sort(d.begin(), d.end());
      double sum = 0;
      for (double x : d) sum += x;
      s.mean_ms = sum / d.size(), s.p50_ms = pct(d, 0.5), s.p95_ms = pct(d, 0.95);
      s.max_ms = d.back();
    }
    if (!n.latencies.empty()) {
      std::vector<double> d = n.latencies;
      std::sort(d.begin(), d.end());
      s.latency_p50_ms = pct(d, 0.5), s.latency_p95_ms = pct(d, 0.95);
    }
    {
      std::lock_guard<std::mutex> lock(m.timing_mutex);  // a node's worker may still report
      s.stages = n.stages;
    }
    result.nodes.push_back(s);
  }
  if (!m.options.summary_path.empty()) {
    std::string err;
    if (!write_summary(m.options.summary_path, result, &err)) {
      // Without its summary the run is not complete (eval reads it): the run fails.
      if (result.ok)
        result.error = err;
      else
        host::log_error(err);
      result.ok = false;
    }
  }
  return result;
}

bool write_summary(const std::string& path, const RunResult& r, std::string* error) {
  // tools/eval's record and writer define the format: the run writes exactly what eval reads.
  records::SummaryRecord summary;
  summary.frames = r.frames, summary.keyframes = r.keyframes, summary.dropped = r.dropped;
  summary.wall_s = r.wall_s, summary.ok = r.ok, summary.error = r.error;
  for (const auto& n : r.nodes) {
    records::NodeTimingRecord t;
    t.node = n.node_class, t.calls = n.calls, t.errors = n.errors, t.dropped = n.dropped;
    t.mean_ms = n.mean_ms, t.p50_ms = n.p50_ms, t.p95_ms = n.p95_ms, t.max_ms = n.max_ms;
    t.latency_p50_ms = n.latency_p50_ms, t.latency_p95_ms = n.latency_p95_ms;
    for (const auto& [name, st] : n.stages) {
      records::StageTimingRecord r;
      r.calls = st.calls, r.total_ms = st.total_ms;
      r.mean_ms = st.calls > 0 ? st.total_ms / st.calls : 0.0;
      t.stages[name] = r;
    }
    summary.nodes[n.id] = t;
  }
  // Atomic (a temporary renamed into place, synced first): a reader sees the old summary or the
  // whole new one, never a cut file, even when the disk fills or the process dies right here.
  std::ostringstream out;
  records::WriteSummaryJson(out, summary);
  return write_file_atomically(path, out.str(), true, error);
}

}  // namespace trailscope::host

namespace trailscope::builtin {

void OfferGraphCamera(NodeContext& context, std::shared_ptr<const CameraModel> camera) {
  if (auto* c = dynamic_cast<host::Context*>(&context)) c->offer_camera(std::move(camera));
}

}  // namespace trailscope::builtin
