// The packet check of `trailscope run --check-packets` (README, "Role contracts"; docs/roles.md):
// what a node emits is held against the invariants its consumers rely on (packets.h states them per
// field), so that a packet they cannot use stops the run with the node, the packet and the broken
// invariant named, instead of a consumer quietly ignoring it. Host-only: the runner and the node
// harness hold one checker per node.
#pragma once

#include <trailscope/packet.h>

#include <cstdint>
#include <map>
#include <string>

namespace trailscope::host {

class PacketChecker {
 public:
  // Empty when `packet` keeps every invariant of its type; otherwise the first broken one, e.g.
  // "idepth is 160x120 but its camera is 320x240 (they must match)". Keyframes are also checked
  // against the earlier keyframes of the same node: a revision never goes down, and none follows
  // the final one. Packet types without invariants pass.
  std::string Check(const Packet& packet);

 private:
  struct KeyframeSeen {
    int revision = 0;
    bool final = false;
  };
  std::map<int64_t, KeyframeSeen> keyframes_;  // keyframe id -> its latest revision
};

// "node 'depth' (depth_lsd) emitted on 'keyframes' a trailscope.Keyframe/1 for frame 12 that its
// consumers cannot use: ..." — the one wording of a failed check, for the runner and the harness.
std::string PacketCheckMessage(const std::string& node, const std::string& node_class,
                               const std::string& port, const Packet& packet,
                               const std::string& broken);

}  // namespace trailscope::host
