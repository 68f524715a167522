// libFuzzer harness: the eval file reader (trailscope::eval::LoadEvalFile: YAML, keys, types,
// names, sequences, configs, Slurm options). It must never crash, hang or throw; a refusal comes
// with file:line:column messages, an accepted file names every sequence and config once.
#include <trailscope/eval/eval_file.h>

#include <fstream>
#include <set>

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trailscope::eval;
  namespace fs = std::filesystem;
  // The layout of configs/eval/: the eval file one folder below the graph files it names (which
  // must exist; their content is not read here).
  static const bool laid_out = [] {
    const fs::path root = trailscope::fuzz::ScratchDir();
    fs::create_directories(root / "eval");
    for (const char* name :
         {"brightband", "detector_2d", "oracle", "original_detector", "paper", "sfm"})
      std::ofstream(root / (std::string(name) + ".yaml")) << "trailscope: 1\n";
    return true;
  }();
  (void)laid_out;
  const std::string path = trailscope::fuzz::WriteFile("eval/eval.yaml", data, size);
  EvalSpec spec;
  std::vector<std::string> errors;
  if (!LoadEvalFile(path, &spec, &errors)) {
    if (errors.empty()) trailscope::fuzz::Finding("refused without a message");
    return 0;
  }
  std::set<std::string> names;
  for (const EvalSequence& s : spec.sequences)
    if (!names.insert("sequence " + s.name).second)
      trailscope::fuzz::Finding("sequence '" + s.name + "' accepted twice");
  for (const EvalConfig& c : spec.configs)
    if (!names.insert("config " + c.name).second)
      trailscope::fuzz::Finding("config '" + c.name + "' accepted twice");
  return 0;
}
