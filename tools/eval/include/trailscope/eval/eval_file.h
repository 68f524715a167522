// The evaluation file of `trailscope eval` (README.md, "Evaluation"): which sequences, which graph
// configs and which seeds to run, read from YAML and validated with file:line:column errors.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "trailscope/eval/slurm_options.h"

namespace trailscope::eval {

// One input sequence and its ground truth. Exactly one of three kinds:
// - kRender: a trailsim scenario rendered on the fly (scenario, seed, frames, width x height) into
//   the cache folder; its ground truth is the rendered folder.
// - kFolder: an existing sequence folder (trailsim layout for ground truth: trail_mask/,
//   groundtruth.txt, ground.txt, obstacle_mask/; whatever is present is used).
// - kPhoto: a photo + trail mask turned into a hovering sequence (trailsim's photo sequence).
struct EvalSequence {
  enum class Kind { kRender, kFolder, kPhoto };
  Kind kind = Kind::kRender;
  std::string name;      // unique; the row label of every table
  std::string scenario;  // kRender
  int seed = 1;          // kRender world seed / kPhoto jitter seed
  int frames = 300;      // kRender, kPhoto
  int width = 640;       // kRender, kPhoto
  int height = 480;
  std::string path;                  // kFolder: the folder (absolute)
  std::string photo;                 // kPhoto: the image (absolute)
  std::string mask;                  // kPhoto: its trail mask (absolute)
  bool optional = false;             // skipped with a message when its input is absent
  std::vector<std::string> configs;  // config names to run on it; empty = all
  int line = 0;                      // position in the eval file, for messages
};

// One closed-loop flight (`flights:` entry `- fly: { scenario, seed, length_m }`, issue 21): each
// config (or the entry's `configs:`), baselines included, flies it with `trailscope fly` once per
// eval seed (the graph seed, --seed-graph); `seed` is the world's. The report gives the distance
// flown (mean ± std over the flights of a scenario) and how many reached the end.
struct EvalFlight {
  std::string name;  // unique among flights; default "<scenario>-<seed>"
  std::string scenario;
  int seed = 1;  // world seed
  double length_m = 100;
  int width = 320;  // fly's default size
  int height = 240;
  std::vector<std::string> configs;  // config names to fly; empty = all, baselines included
  int line = 0;
};

// One graph config: a graph file plus `--set` overrides. A baseline (the eval file's `baselines:`)
// is run like a config, on every sequence with trail ground truth and every seed, but reported
// beside the fixed region as a reference to beat, not as a contender: its hit rates are columns of
// the trail-success tables and grey bars of the plots; it has no rows, speed pass or examples.
struct EvalConfig {
  std::string name;              // unique among configs and baselines; column / legend label
  std::string path;              // graph file (absolute)
  std::vector<std::string> set;  // "NODE.PARAM=VALUE", passed as --set
  bool baseline = false;         // from `baselines:`
  int line = 0;
};

// Which frames are the "keyframes" of trail success (the paper scores keyframes only):
// kEveryN: every `keyframe_every`-th frame (seq % N == 0), the same frames for every config, so the
//          2-D detector and the 3-D aided one are scored on one set (default);
// kRun:    the frames each run marked as keyframes in frames.jsonl (a 2-D run has none).
enum class KeyframeMode { kEveryN, kRun };

struct EvalSpec {
  std::string file;                     // the eval file (absolute)
  std::vector<EvalSequence> sequences;  // may be empty when `flights:` is not
  std::vector<EvalFlight> flights;
  // `configs:` first, then `baselines:` (EvalConfig::baseline), so an index names either.
  std::vector<EvalConfig> configs;
  std::vector<int> seeds;
  KeyframeMode keyframe_mode = KeyframeMode::kEveryN;
  int keyframe_every = 10;  // kEveryN period (frames); 10 = depth_oracle's keyframe_every
  std::string cache;        // render cache folder (absolute; "" = <output>/sequences)
  // `plugin_paths:` folders (absolute), searched for plugins by every run (`--plugin-path` each,
  // before the graph file's own plugin_paths and the standard folders).
  std::vector<std::string> plugin_paths;
  SlurmOptions slurm;  // `slurm:` map, for --executor slurm (the command line wins)
  // Trail success and the validator score only frames with seq >= this (e.g. 50: after the
  // detector's learning phase); 0 = every frame.
  int first_scored_frame = 0;
};

// Reads and validates an eval file. Relative paths are relative to the file's folder. Returns
// false and appends one "file:line:column: error: ..." message per problem (all of them: unknown
// keys, wrong types, missing or duplicate names, missing config files, unknown scenarios).
bool LoadEvalFile(const std::string& path, EvalSpec* spec, std::vector<std::string>* errors);

}  // namespace trailscope::eval
