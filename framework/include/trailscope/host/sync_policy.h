// The sync policies of inputs (docs/architecture.md, "Multi-rate streams"): what an input keeps
// when a packet arrives, and which packet one call of process() sees. This is the only copy: the
// runner's schedulers and the node harness (trailscope/testing/node_harness.h) both call it, so a
// node's own test exercises exactly what a graph run does.
#pragma once

#include <trailscope/contract.h>
#include <trailscope/node.h>
#include <trailscope/packet.h>

#include <cstddef>
#include <cstdint>
#include <deque>

namespace trailscope::host {

// Packets an exact / latest_before input (and a back edge) keeps for its lookups.
constexpr size_t kSyncHistory = 256;

// Adds `packet` to an input's buffer as its policy says: a trigger waits until it runs (at most
// `trigger_capacity` pending, the oldest giving way; 0 = no bound, as in replay), a queue keeps
// `queue_size` (dropping the oldest or the newest), exact, latest_before and back edges keep the
// last kSyncHistory. Returns how many packets were dropped (counted in the node's `dropped`).
int64_t BufferPacket(const InputSpec& spec, bool back_edge, size_t trigger_capacity,
                     PacketPtr packet, std::deque<PacketPtr>* buffer);

// Fills `slot` for the call triggered by the packet at (seq, t_ns): the trigger itself; exact: the
// newest buffered packet of the same seq; latest_before: the newest with t_ns at or before the
// trigger's, its age in ms, and `stale` instead of the packet when it is older than max_age_ms;
// queue: everything queued since the last call (the buffer is emptied), the newest as the packet.
// Not for back edges (SelectBackEdge).
void SelectPacket(const InputSpec& spec, int64_t seq, int64_t t_ns, const PacketPtr& trigger,
                  std::deque<PacketPtr>* buffer, Inputs::Slot* slot);

// What a back edge delivers (docs/conventions.md, "Graph files"): in replay the packet its producer
// emitted for frame `previous` (none on frame 0, or when it emitted none for that frame), so the
// loop is as deterministic as the rest of replay; in realtime the producer's latest packet,
// whatever frame it is of, as a controller's latest command reaches a drone.
PacketPtr SelectBackEdge(const std::deque<PacketPtr>& buffer, int64_t previous, bool realtime);

}  // namespace trailscope::host
