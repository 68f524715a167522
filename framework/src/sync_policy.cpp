#include <trailscope/host/sync_policy.h>

#include <utility>

namespace trailscope::host {

int64_t BufferPacket(const InputSpec& spec, bool back_edge, size_t trigger_capacity,
                     PacketPtr packet, std::deque<PacketPtr>* buffer) {
  int64_t dropped = 0;
  buffer->push_back(std::move(packet));
  if (back_edge) {  // a history, whatever the contract's sync says
    if (buffer->size() > kSyncHistory) buffer->pop_front();
  } else if (spec.sync == SyncPolicy::kQueue) {
    while (static_cast<int>(buffer->size()) > spec.queue_size) {
      if (spec.drop == DropPolicy::kOldest)
        buffer->pop_front();
      else
        buffer->pop_back();  // newest: the one just queued gives way
      ++dropped;
    }
  } else if (spec.sync == SyncPolicy::kTrigger) {
    // Realtime: a node that cannot keep up drops its oldest pending trigger, counted where it
    // happens. Replay keeps every trigger (capacity 0).
    if (trigger_capacity > 0 && buffer->size() > trigger_capacity) {
      buffer->pop_front();
      ++dropped;
    }
  } else if (buffer->size() > kSyncHistory) {
    buffer->pop_front();
  }
  return dropped;
}

void SelectPacket(const InputSpec& spec, int64_t seq, int64_t t_ns, const PacketPtr& trigger,
                  std::deque<PacketPtr>* buffer, Inputs::Slot* slot) {
  switch (spec.sync) {
    case SyncPolicy::kTrigger:
      slot->packet = trigger;
      break;
    case SyncPolicy::kExact:
      for (auto it = buffer->rbegin(); it != buffer->rend(); ++it)
        if ((*it)->seq == seq) {
          slot->packet = *it;
          break;
        }
      break;
    case SyncPolicy::kLatestBefore: {
      PacketPtr best;
      for (const auto& p : *buffer)
        if (p->t_ns <= t_ns && (!best || p->t_ns >= best->t_ns)) best = p;
      if (best) {
        slot->age_ms = (t_ns - best->t_ns) / 1e6;
        if (spec.max_age_ms > 0 && slot->age_ms > spec.max_age_ms)
          slot->stale = true;
        else
          slot->packet = best;
      }
      break;
    }
    case SyncPolicy::kQueue:
      slot->queue.assign(buffer->begin(), buffer->end());
      if (!slot->queue.empty()) slot->packet = slot->queue.back();
      buffer->clear();
      break;
  }
}

PacketPtr SelectBackEdge(const std::deque<PacketPtr>& buffer, int64_t previous, bool realtime) {
  if (realtime) return buffer.empty() ? nullptr : buffer.back();
  if (previous < 0) return nullptr;
  for (auto it = buffer.rbegin(); it != buffer.rend(); ++it)
    if ((*it)->seq == previous) return *it;
  return nullptr;
}

}  // namespace trailscope::host
