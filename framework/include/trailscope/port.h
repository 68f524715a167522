// Typed ports (docs/architecture.md, "Nodes"; MediaPipe api2's style): a port is declared once, as
// a constant that carries its name and its packet type; the contract and process() both use it.
// A misspelt port is then an unknown identifier and a packet of the wrong type on a port a type
// error, both found by the compiler instead of at run time.
//
//   class MyDetector : public trailscope::Node {
//     static constexpr trailscope::InputPort<trailscope::Frame> kFrames{"frames"};
//     static constexpr trailscope::OutputPort<trailscope::TrailEstimate> kTrail{"trail"};
//     static trailscope::NodeContract contract() {
//       trailscope::NodeContract c;
//       c.input(kFrames, "frames to look at", trailscope::SyncPolicy::kTrigger);
//       c.output(kTrail, "the hypothesis");
//       ...
//     }
//     trailscope::Status process(trailscope::Inputs& in, trailscope::Outputs& out) override {
//       auto frame = in.get(kFrames);  // std::shared_ptr<const Frame>
//       ...
//       out.emit(kTrail, estimate);    // must be a std::shared_ptr<TrailEstimate>
//     }
//   };
//
// The graph file and the framework still name ports by their strings; the constants are the
// author's side. They are plain data: nothing of the plugin ABI changes.
#pragma once

namespace trailscope {

// An input port of packets of type T (a Packet with T::kTypeKey).
template <class T>
struct InputPort {
  using Type = T;
  const char* name;
};

// An output port of packets of type T.
template <class T>
struct OutputPort {
  using Type = T;
  const char* name;
};

}  // namespace trailscope
