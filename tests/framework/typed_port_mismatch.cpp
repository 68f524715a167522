// Must NOT compile (tests/framework/CMakeLists.txt, typed_port_mismatch_does_not_compile): a packet
// of another type emitted on a typed port (port.h) is refused by the compiler, with the reason.
#include <trailscope/node.h>
#include <trailscope/packets.h>

namespace trailscope {

void EmitsACameraPoseOnATrailPort(Outputs& out) {
  constexpr OutputPort<TrailEstimate> kTrail{"trail"};
  out.emit(kTrail, std::make_shared<CameraPose>());
}

}  // namespace trailscope
