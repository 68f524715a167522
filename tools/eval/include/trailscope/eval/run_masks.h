// The mask files of a run (`--save-masks`): masks/<seq 6 digits>_trail.png (hypothesis region,
// 255 inside) and masks/<seq>_obstacles.png (255 = obstacle).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace trailscope::eval {

// <run_dir>/masks/000042_trail.png. Throws std::invalid_argument for seq < 0 or > 999999.
std::string TrailMaskPath(const std::string& run_dir, int64_t seq);
std::string ObstacleMaskPath(const std::string& run_dir, int64_t seq);

// Reads a mask PNG as CV_8UC1 with 255 where the file is non-zero (any channel count is read as
// grey). A missing or unreadable file throws ReadError naming it.
cv::Mat ReadMask(const std::string& path);

}  // namespace trailscope::eval
