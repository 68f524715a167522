// The framework's side of a node's Inputs and Outputs (node.h keeps it private, so a plugin author
// sees only what a node calls): filling the input slots for one call, and taking what the call
// emitted. The runner's schedulers and the node harness use it.
#pragma once

#include <trailscope/node.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trailscope::host {

class FrameworkAccess {
 public:
  using Emissions = std::vector<std::pair<std::string, std::shared_ptr<Packet>>>;
  // Starts a call triggered by `trigger` (seq -1 and no trigger for a source): every slot empty.
  static void Reset(Inputs* in, int64_t seq, int64_t t_ns, PacketPtr trigger) {
    in->reset(seq, t_ns, std::move(trigger));
  }
  // The slot of input `port`, made when it is not there yet.
  static Inputs::Slot& Slot(Inputs* in, const std::string& port) { return in->slot_mut(port); }
  static Emissions& Emitted(Outputs* out) { return out->emitted(); }
  // emit's promise (node.h): a packet emitted with its seq unset (-1) describes the trigger's
  // frame and gets the trigger's seq and t_ns. A source's call has no trigger: it stamps its own.
  static void StampFromTrigger(Outputs* out, const Inputs& in) {
    if (!in.trigger()) return;
    for (auto& emission : out->emitted())
      if (emission.second && emission.second->seq < 0)
        emission.second->seq = in.seq(), emission.second->t_ns = in.t_ns();
  }
};

}  // namespace trailscope::host
