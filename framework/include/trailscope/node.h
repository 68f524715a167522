// The node contract of every stage (docs/architecture.md, "Nodes"). The framework never calls
// one node from two threads at once. A node may own worker threads, started in configure and joined
// in finish, and emit from them with NodeContext::emit_async; in replay it must give the same
// outputs as if it waited for them at every frame.
#pragma once

#include <trailscope/camera.h>
#include <trailscope/contract.h>
#include <trailscope/packet.h>
#include <trailscope/params.h>
#include <trailscope/status.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace trailscope {

namespace host {
class FrameworkAccess;  // the runner's and the node harness's side of Inputs and Outputs
}

enum class LogLevel { kDebug, kInfo, kWarning, kError };

// What a node sees of its inputs for one call of process(). Filled by the framework per the sync
// policies.
class Inputs {
 public:
  struct Slot {
    PacketPtr packet;  // the packet picked for this call; null = absent
    std::vector<PacketPtr>
        queue;  // queue policy: everything queued since the last call, oldest first
    double age_ms =
        std::numeric_limits<double>::quiet_NaN();  // latest_before: trigger t − packet t
    bool stale = false;  // latest_before: a packet existed but was older than max_age_ms
  };

  int64_t seq() const { return seq_; }  // of the trigger packet (-1 for sources)
  int64_t t_ns() const { return t_ns_; }
  const PacketPtr& trigger() const { return trigger_; }

  PacketPtr get(const std::string& port) const { return slot(port).packet; }
  template <class T>
  std::shared_ptr<const T> get(const std::string& port) const {
    return cast<T>(slot(port).packet, port);
  }
  template <class T>
  std::vector<std::shared_ptr<const T>> queue(const std::string& port) const {
    std::vector<std::shared_ptr<const T>> out;
    for (const auto& p : slot(port).queue) out.push_back(cast<T>(p, port));
    return out;
  }
  double age_ms(const std::string& port) const { return slot(port).age_ms; }
  bool stale(const std::string& port) const { return slot(port).stale; }
  // The same, from a typed port constant (port.h).
  template <class T>
  std::shared_ptr<const T> get(InputPort<T> port) const {
    return get<T>(port.name);
  }
  template <class T>
  std::vector<std::shared_ptr<const T>> queue(InputPort<T> port) const {
    return queue<T>(port.name);
  }
  template <class T>
  double age_ms(InputPort<T> port) const {
    return age_ms(port.name);
  }
  template <class T>
  bool stale(InputPort<T> port) const {
    return stale(port.name);
  }

 private:
  // The framework fills the slots (host/framework_access.h); a node only reads them.
  friend class host::FrameworkAccess;
  void reset(int64_t seq, int64_t t_ns, PacketPtr trigger) {
    seq_ = seq, t_ns_ = t_ns, trigger_ = std::move(trigger);
    for (auto& kv : slots_) kv.second = Slot{};
  }
  Slot& slot_mut(const std::string& port) { return slots_[port]; }
  const Slot& slot(const std::string& port) const {
    auto it = slots_.find(port);
    if (it == slots_.end()) throw std::logic_error("no input port '" + port + "'");
    return it->second;
  }
  template <class T>
  static std::shared_ptr<const T> cast(const PacketPtr& p, const std::string& port) {
    if (!p) return nullptr;
    if (std::strcmp(p->type_key(), T::kTypeKey) != 0)
      throw std::logic_error("input '" + port + "' holds " + p->type_key() + ", not " +
                             T::kTypeKey);
    return std::static_pointer_cast<const T>(p);
  }
  int64_t seq_ = -1, t_ns_ = 0;
  PacketPtr trigger_;
  std::map<std::string, Slot> slots_;
};

// Where a node puts what it produces during one call. A packet emitted with its seq unset (-1, as
// made) describes the trigger's frame: the framework gives it the trigger's seq and t_ns. Set seq
// and t_ns yourself for a packet about another frame (a keyframe's, a source's own).
class Outputs {
 public:
  template <class T>
  void emit(const std::string& port, std::shared_ptr<T> packet) {
    static_assert(!std::is_const<T>::value, "emit a freshly made packet; the framework stamps it");
    emitted_.emplace_back(port, std::static_pointer_cast<Packet>(std::move(packet)));
  }
  // The same on a typed port (port.h): the packet must be of the port's type.
  template <class T, class U>
  void emit(OutputPort<T> port, std::shared_ptr<U> packet) {
    static_assert(std::is_same<T, U>::value, "the packet's type is not the port's");
    emit(std::string(port.name), std::move(packet));
  }

 private:
  // The framework takes what was emitted (host/framework_access.h).
  friend class host::FrameworkAccess;
  std::vector<std::pair<std::string, std::shared_ptr<Packet>>>& emitted() { return emitted_; }
  std::vector<std::pair<std::string, std::shared_ptr<Packet>>> emitted_;
};

// What the framework offers a node beyond its inputs.
class NodeContext {
 public:
  virtual ~NodeContext();
  virtual const std::string& node_id() const = 0;
  // Derived from the graph seed and the node id: every random choice of the node comes from it.
  virtual uint64_t seed() const = 0;
  // The camera of the graph (--camera > graph `camera:` > camera.yaml in the input folder); may be
  // null.
  virtual std::shared_ptr<const CameraModel> camera() const = 0;
  virtual bool realtime() const = 0;
  // Graph variables: "input", "camera", "output", plus "graph_dir" (folder of the graph file).
  virtual std::string variable(const std::string& name) const = 0;
  virtual void log(LogLevel level, const std::string& message) = 0;
  // Thread-safe emission from a node's own worker threads; delivered at the start of the next
  // frame.
  virtual void emit_async(const std::string& port, std::shared_ptr<Packet> packet) = 0;
  // The same on a typed port (port.h): the packet must be of the port's type.
  template <class T, class U>
  void emit_async(OutputPort<T> port, std::shared_ptr<U> packet) {
    static_assert(std::is_same<T, U>::value, "the packet's type is not the port's");
    emit_async(std::string(port.name), std::static_pointer_cast<Packet>(std::move(packet)));
  }
  // Sources: how many frames are expected, for the progress line and ETA (0 = unknown).
  virtual void set_expected_frames(int64_t n) = 0;
  // Per-node processing time (ms) spent on frame `seq` so far, for run outputs (`timings_ms`).
  virtual std::map<std::string, double> frame_timings(int64_t seq) const = 0;
  // `trailscope run --profile`: a node reports the time of one of its internal stages (any clock
  // the node states in its docs; thread-safe, from worker threads too); summary.json gets each
  // stage's calls, mean and total. Off, profiling() is false and record_stage does nothing.
  virtual bool profiling() const { return false; }
  virtual void record_stage(const std::string& stage, double ms) {
    (void)stage;
    (void)ms;
  }
};

class Node {
 public:
  virtual ~Node();
  virtual Status configure(const Params& params, NodeContext& context) = 0;  // validate, allocate
  virtual Status process(Inputs& inputs, Outputs& outputs) = 0;              // once per trigger
  virtual Status finish(Outputs& outputs);                                   // end of stream: flush
};

}  // namespace trailscope
