// Packet: the base of everything that travels between nodes (docs/architecture.md, "Data on the
// wire"). Packets are immutable once emitted and travel as std::shared_ptr<const T>. Every type is
// defined once, in libtrailscope_core.so, with an out-of-line virtual destructor, and answers a
// stable type key that graph validation compares (never typeid: it breaks across libraries).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace trailscope {

struct Packet {
  virtual ~Packet();
  virtual const char* type_key() const = 0;

  int64_t seq = -1;  // the source frame this packet describes (0-based index in the source)
  int64_t t_ns = 0;  // sensor time of that frame, nanoseconds
  int64_t available_seq =
      -1;  // the frame during whose processing it was produced; set by the framework
};

using PacketPtr = std::shared_ptr<const Packet>;

// Declares the stable key of a packet type: `static constexpr const char* kTypeKey` plus the
// override.
#define TRAILSCOPE_PACKET_TYPE(key)            \
  static constexpr const char* kTypeKey = key; \
  const char* type_key() const override { return key; }

}  // namespace trailscope
