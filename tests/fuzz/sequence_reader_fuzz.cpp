// libFuzzer harness: the trailsim sequence reader (trailscope::trailsim::SequenceReader:
// camera.yaml, times.txt, groundtruth.txt, ground.txt, scenario.yaml of a sequence folder). The
// input is split at NUL bytes into those five files (a part left out: the file is absent). The
// reader must never crash or hang, and may throw only std::runtime_error with a message; a folder
// it accepts has increasing finite times and finite poses and planes for every frame it says it
// has.
#include <trailscope/trailsim/sequence_reader.h>

#include <cmath>
#include <fstream>

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  static const char* const kFiles[] = {"camera.yaml", "times.txt", "groundtruth.txt", "ground.txt",
                                       "scenario.yaml"};
  const fs::path dir = trailscope::fuzz::ScratchDir() / "sequence";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const std::vector<std::string> parts = trailscope::fuzz::SplitAtNul(data, size, 5);
  for (size_t i = 0; i < parts.size(); ++i) std::ofstream(dir / kFiles[i]) << parts[i];
  try {
    const trailscope::trailsim::SequenceReader seq(dir.string());
    double last = -INFINITY;
    for (int i = 0; i < seq.size(); ++i) {
      const double t = seq.time_s(i);
      if (!std::isfinite(t) || !(t > last))
        trailscope::fuzz::Finding("frame " + std::to_string(i) + " has time " + std::to_string(t) +
                                  " after " + std::to_string(last));
      last = t;
      if (seq.has_poses() && !seq.pose(i).matrix().allFinite())
        trailscope::fuzz::Finding("frame " + std::to_string(i) + " has a pose that is not finite");
      if (seq.has_ground() && !(seq.ground(i).n.allFinite() && std::isfinite(seq.ground(i).d)))
        trailscope::fuzz::Finding("frame " + std::to_string(i) + " has a plane that is not finite");
    }
    const auto& cam = seq.camera();
    if (!(cam.fx > 0 && cam.fy > 0 && cam.width > 0 && cam.height > 0))
      trailscope::fuzz::Finding("accepted a camera with fx " + std::to_string(cam.fx));
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).empty()) trailscope::fuzz::Finding("refused without a message");
  }
  return 0;
}
