// "Photos as sequences" (conventions.md): a still photo becomes a hovering-drone sequence — the
// largest 4:3 window of the photo, scaled to 92%, moved each frame by a damped random walk, resized
// to 640x480; its trail mask gets the same crop. No depth, no poses: 2-D configs only.
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/trailsim/pinhole_camera.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace trailscope::trailsim {

struct PhotoSequenceOptions {
  int frames = 100;  // frames to make
  int width = 640;   // output size (conventions.md: 640x480)
  int height = 480;
  double window_scale = 0.92;  // crop window relative to the largest 4:3 window (conventions.md)
  double jitter_sigma =
      0.004;  // random-walk step std, fraction of the window size (conventions.md)
  double jitter_damping = 0.8;  // offset_k = damping * offset_{k-1} + step (conventions.md)
  double fps = 50.0;            // times.txt: frame i at i / fps
  int png_compression = 1;      // zlib level of the PNGs

  bool IsValid(std::string* error) const;
};

// The jittered crops of one photo; frame i is a pure function of (photo, mask, options, seed, i).
class PhotoSequence {
 public:
  // `mask` may be empty (no trail mask); otherwise CV_8U of the photo's size.
  // Throws std::invalid_argument for an empty photo, a mask of another size or invalid options.
  PhotoSequence(const cv::Mat& photo, const cv::Mat& mask, const PhotoSequenceOptions& options,
                uint64_t seed);

  int size() const { return static_cast<int>(offsets_.size()); }
  // Frame i (CV_8UC3) and its mask (CV_8U, 255 inside; empty without a mask).
  void frame(int i, cv::Mat* bgr, cv::Mat* mask) const;
  // Window offset of frame i from the centred window, in photo pixels.
  cv::Point2d offset(int i) const { return offsets_.at(static_cast<size_t>(i)); }
  // fx = fy = 500, cx = 320, cy = 240 at 640x480 (scaled with the width for other sizes).
  PinholeCamera camera() const;

 private:
  PhotoSequenceOptions opt_;
  cv::Mat photo_small_, mask_small_;  // photo resized so that the window maps 1:1 to the output
  double scale_ = 1;                  // output pixels per photo pixel
  cv::Size photo_size_;
  cv::Point2d centre_;  // window centre in photo pixels
  std::vector<cv::Point2d> offsets_;
};

// Reads the photo (and mask, when `mask_path` is not empty) and writes the sequence into `dir`:
// rgb/, trail_mask/ (with a mask), times.txt, camera.yaml, scenario.yaml.
WriteSummary write_photo_sequence(const std::string& photo_path, const std::string& mask_path,
                                  const std::string& dir, uint64_t seed,
                                  const PhotoSequenceOptions& options,
                                  const std::function<void(int, int)>& progress = {});

}  // namespace trailscope::trailsim
