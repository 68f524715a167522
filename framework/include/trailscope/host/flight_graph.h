// `trailscope fly` (issue 21): a run graph turned into a closed-loop flight graph. The config's
// source is replaced by source_trailsim_live, a controller_trail node is added that steers on the
// config's trail estimate, ground plane and validation, its commands go back to the source through
// a back edge, a flight_scorer scores the flight from the source's gt_flight, and depth_oracle
// nodes take their ground truth from the source's gt_* ports. The result is a graph file, written
// beside the flight's outputs and validated like any other (the gt_* rule, back edges, cycles).
#pragma once

#include <trailscope/host/graph.h>

#include <cstdint>
#include <string>

namespace trailscope::host {

struct FlightSpec {
  std::string scenario;
  uint64_t world_seed = 0;
  double length_m = 100;
  int width = 320, height = 240;
  std::string config;  // recorded in flight.json
  // --realtime: the source delays each command by the pipeline's measured time on its frame and
  // skips the camera frames meanwhile (source_trailsim_live's latency_nodes: every node but the
  // source, the sinks and the scorer).
  bool simulated_realtime = false;
};

// YAML text of the flight graph made from the validated run graph `run`. False with a message
// when the graph has no single source to replace or already has the node ids the flight adds.
bool MakeFlightGraph(const ValidatedGraph& run, const FlightSpec& spec, std::string* yaml,
                     std::string* error);

}  // namespace trailscope::host
