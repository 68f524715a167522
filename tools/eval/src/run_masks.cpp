#include "trailscope/eval/run_masks.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "trailscope/records/read_error.h"

namespace trailscope::eval {
namespace {

std::string MaskPath(const std::string& run_dir, int64_t seq, const char* suffix) {
  if (seq < 0 || seq > 999999) {
    throw std::invalid_argument("mask path: seq must be in 0..999999 (6 digits)");
  }
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld_%s.png", static_cast<long long>(seq), suffix);
  return (std::filesystem::path(run_dir) / "masks" / name).string();
}

}  // namespace

std::string TrailMaskPath(const std::string& run_dir, int64_t seq) {
  return MaskPath(run_dir, seq, "trail");
}

std::string ObstacleMaskPath(const std::string& run_dir, int64_t seq) {
  return MaskPath(run_dir, seq, "obstacles");
}

cv::Mat ReadMask(const std::string& path) {
  if (!std::filesystem::exists(path)) throw records::ReadError(path, 0, "mask file does not exist");
  const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw records::ReadError(path, 0, "cannot decode the mask image");
  return image != 0;
}

}  // namespace trailscope::eval
