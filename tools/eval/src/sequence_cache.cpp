// The render cache (sequence_cache.h).
#include "trailscope/eval/sequence_cache.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "trailscope/trailsim/photo_sequence.h"
#include "trailscope/trailsim/scenario_params.h"
#include "trailscope/trailsim/sequence_writer.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

// Written last into a rendered cache folder: a folder without it is an interrupted render.
constexpr const char* kCompleteMarker = ".trailscope_eval_complete";

}  // namespace

std::string SequenceCacheName(const EvalSequence& s) {
  std::ostringstream o;
  if (s.kind == EvalSequence::Kind::kRender)
    o << s.scenario;
  else
    o << "photo_" << fs::path(s.photo).stem().string();
  o << "_seed" << s.seed << "_f" << s.frames << "_" << s.width << "x" << s.height;
  return o.str();
}

std::string SequenceDir(const EvalSequence& s, const std::string& cache) {
  if (s.kind == EvalSequence::Kind::kFolder) return s.path;
  return (fs::path(cache) / SequenceCacheName(s)).string();
}

std::string MissingSequenceInput(const EvalSequence& s) {
  if (s.kind == EvalSequence::Kind::kFolder && !fs::is_directory(s.path))
    return "sequence folder not found: " + s.path;
  if (s.kind == EvalSequence::Kind::kPhoto &&
      (!fs::is_regular_file(s.photo) || !fs::is_regular_file(s.mask)))
    return "photo or mask not found: " + s.photo;
  return "";
}

bool SequenceReady(const EvalSequence& s, const std::string& cache) {
  return s.kind == EvalSequence::Kind::kFolder ||
         fs::exists(fs::path(SequenceDir(s, cache)) / kCompleteMarker);
}

std::string RenderSequence(const EvalSequence& s, const std::string& cache) {
  if (s.kind == EvalSequence::Kind::kFolder) return "";
  const std::string missing = MissingSequenceInput(s);
  if (!missing.empty()) return missing;
  const std::string dir = SequenceDir(s, cache);
  const std::string tmp = dir + ".partial";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  trailsim::WriteSummary w;
  try {
    if (s.kind == EvalSequence::Kind::kRender) {
      const trailsim::World world = trailsim::make_world(trailsim::scenario_by_name(s.scenario),
                                                         static_cast<uint64_t>(s.seed), s.frames);
      w = trailsim::write_sequence(world, trailsim::camera_for_size(s.width, s.height), s.frames,
                                   tmp);
    } else {
      trailsim::PhotoSequenceOptions po;
      po.frames = s.frames;
      po.width = s.width;
      po.height = s.height;
      w = trailsim::write_photo_sequence(s.photo, s.mask, tmp, static_cast<uint64_t>(s.seed), po);
    }
  } catch (const std::exception& e) {
    w.reason = e.what();
  }
  if (!w.ok()) return "could not make the sequence: " + w.reason;
  fs::remove_all(dir, ec);
  fs::rename(tmp, dir, ec);
  if (ec) return "could not move " + tmp + " to " + dir + ": " + ec.message();
  std::ofstream marker(fs::path(dir) / kCompleteMarker);
  marker << "ok\n";
  if (!marker) return "could not write " + (fs::path(dir) / kCompleteMarker).string();
  return "";
}

}  // namespace trailscope::eval
