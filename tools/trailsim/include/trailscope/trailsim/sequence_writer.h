// Writes a rendered sequence in the trailsim folder layout (README.md; the file names and line
// formats are libs/records' trailscope/records/sequence_layout.h): camera.yaml, scenario.yaml,
// times.txt, groundtruth.txt, ground.txt, rgb/, depth/, trail_mask/, obstacle_mask/.
#pragma once

#include <functional>
#include <string>

#include "trailscope/trailsim/renderer.h"

namespace trailscope::trailsim {

struct WriteOptions {
  bool apply_effects = true;  // apply world.params.effects to rgb/ (ground truth is never affected)
  int png_compression = 1;    // zlib level of the PNGs (1 = fast; 9 = small)
  // PNG encoding on a separate thread while the next frame renders (0 = all on the calling
  // thread). The files are the same either way; this only helps on more than one core.
  int writer_threads = 0;
  // Called after each frame with (frames done, frames total); may be empty.
  std::function<void(int, int)> progress;
};

struct WriteSummary {
  int frames = 0;
  double render_s = 0;  // time spent rendering (+ effects)
  double write_s = 0;   // time spent encoding and writing files (on the writer thread if any)
  std::string reason;   // empty on success, else why writing stopped
  bool ok() const { return reason.empty(); }
};

// Renders frames 0..frames-1 of `world`'s flight and writes them to `dir` (created if needed;
// existing files of the layout are overwritten).
WriteSummary write_sequence(const World& world, const PinholeCamera& camera, int frames,
                            const std::string& dir, const WriteOptions& options = {});

}  // namespace trailscope::trailsim
