// The schedulers (docs/architecture.md, "Threading model"). Replay (default): every node inline in
// frame order; the same input, config and seed give the same results. Realtime: the source is paced
// to its timestamps and every other node runs on its own thread, so branches that do not depend on
// each other run concurrently; a node waits only for its `exact` inputs; slow nodes run on the
// newest frame whose exact inputs are complete, the others on a bounded queue (the trigger input's
// queue_size); what cannot be kept up with is dropped and counted in that node's `dropped`.
#pragma once

#include <trailscope/host/graph.h>
#include <trailscope/status.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace trailscope::host {

// Runs one node call; an exception becomes an error Status, so nothing a node throws escapes the
// graph (the runner and the node harness both call nodes through it).
template <class F>
Status Guarded(F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    return Status::Error(std::string("exception: ") + e.what());
  } catch (...) {
    return Status::Error("unknown exception");
  }
}

struct RunOptions {
  bool realtime = false;
  // Realtime: wait for each frame's time and drop the frames that are already late. Off for live
  // sources, which block until a frame arrives and keep only the newest themselves.
  bool pace_sources = true;
  // Library threads (OpenCV's parallel_for_, which the nodes' parallel loops use): 0 = the default,
  // 1 in replay (docs/conventions.md) and the machine's cores in realtime. Nodes parallelise where
  // their outputs stay bit-identical for every N.
  int threads = 0;
  bool profile = false;  // --profile: nodes' internal stages (NodeContext::record_stage) in summary
  // --check-packets: every emitted packet is held against its type's invariants (packet_check.h);
  // the first one broken stops the run, naming the node, the port, the packet and the invariant.
  // The Runner turns it on also when the environment has TRAILSCOPE_CHECK_PACKETS=1.
  bool check_packets = false;
  bool progress = false;     // a progress line (frames, fps, ETA) on stderr
  std::string summary_path;  // where summary.json goes; empty = none
  // Non-zero (a signal number, stop_signals.h): stop after the current frame, finish every node
  // and fail with "interrupted".
  const std::atomic<int>* stop = nullptr;
};

struct NodeStats {
  std::string id, node_class;
  int64_t calls = 0, errors = 0, dropped = 0;
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;  // per call
  // From the frame's arrival in the graph (the source handing it over) to the end of this node's
  // call on it: what a consumer of the node's output waits in all.
  double latency_p50_ms = 0, latency_p95_ms = 0;
  struct Stage {
    int64_t calls = 0;
    double total_ms = 0;
  };
  std::map<std::string, Stage> stages;  // --profile
};

struct RunResult {
  bool ok = false;
  std::string error;    // first fatal error, naming node and frame
  int interrupted = 0;  // the signal that stopped the run (RunOptions::stop), 0 if none
  int64_t frames = 0;   // frames the source emitted and the graph processed
  int64_t dropped = 0;  // the sum of every node's dropped (realtime; 0 in replay)
  int64_t keyframes = 0;
  double wall_s = 0;
  std::vector<NodeStats> nodes;
};

class Runner {
 public:
  Runner(ValidatedGraph graph, RunOptions options);
  ~Runner();
  // Loads the camera and creates and configures every node; false with a message naming the node.
  bool configure(std::string* error);
  RunResult run();

  struct Impl;  // implementation detail (runner.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

// summary.json (docs/conventions.md, "Run outputs").
bool write_summary(const std::string& path, const RunResult& result, std::string* error);

// The seed a node gets (NodeContext::seed) from the graph seed and its id (docs/conventions.md,
// "Seeds"): splitmix64 over the graph seed and the FNV-1a hash of the id. Tools that run an
// algorithm core outside a graph call this to reproduce a graph run exactly.
uint64_t node_seed(uint64_t graph_seed, const std::string& node_id);

}  // namespace trailscope::host
