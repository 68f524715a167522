// The part of each frame the SLAM core works on: the largest window whose sides are multiples of
// 16, centred in the frame. The five-level pyramid halves the image four times (2x2 averaging), so
// the core needs sides divisible by 16; frames of any other size (KITTI's 1241x376, 1226x370) are
// cropped by at most 15 pixels per side rather than padded (padding would add texture-free or
// mirrored pixels that stereo would give depths). Everything the core returns is in the input's
// pixel frame: keyframe images at the input size, NaN outside the window; poses are unaffected
// (a crop moves the principal point, not the camera).
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "trailscope/depth_lsd/intrinsics.h"

namespace trailscope::depth_lsd {

struct WorkWindow {
  PinholeCamera input;  // the frames' camera and size
  PinholeCamera work;   // the cropped camera: principal point shifted by the offset, sides % 16 = 0
  cv::Rect rect;        // the window in input pixels

  // Throws std::invalid_argument when fx, fy are not positive or a side is shorter than 16.
  static WorkWindow For(const PinholeCamera& input) {
    if (!(input.fx > 0 && input.fy > 0))
      throw std::invalid_argument("lsd::Intrinsics: fx, fy must be > 0");
    if (input.width < 16 || input.height < 16)
      throw std::invalid_argument("lsd::Intrinsics: frames must be at least 16x16, got " +
                                  std::to_string(input.width) + "x" + std::to_string(input.height));
    WorkWindow w;
    w.input = input;
    const int ww = input.width / 16 * 16, wh = input.height / 16 * 16;
    w.rect = cv::Rect((input.width - ww) / 2, (input.height - wh) / 2, ww, wh);
    w.work = input;
    w.work.width = ww, w.work.height = wh;
    w.work.cx = input.cx - w.rect.x, w.work.cy = input.cy - w.rect.y;
    return w;
  }

  // The window of an input-sized image (a view, no copy). Throws std::invalid_argument for an
  // image of another size.
  cv::Mat Crop(const cv::Mat& image) const {
    if (image.cols != input.width || image.rows != input.height)
      throw std::invalid_argument("lsd: frame is " + std::to_string(image.cols) + "x" +
                                  std::to_string(image.rows) + ", the camera's size is " +
                                  std::to_string(input.width) + "x" + std::to_string(input.height));
    return image(rect);
  }

  // A work-sized CV_32F image placed into an input-sized one filled with `outside`.
  cv::Mat Embed(const cv::Mat& work_image, float outside) const {
    cv::Mat out(input.height, input.width, CV_32F);
    // std::fill_n, not a cv::Scalar fill (OpenCV copies a non-zero scalar 48 bytes at a time),
    // and only when the copy below leaves pixels unwritten.
    if (rect.size() != out.size() || work_image.size() != rect.size() ||
        work_image.type() != CV_32F)
      std::fill_n(out.ptr<float>(), out.total(), outside);
    work_image.copyTo(out(rect));
    return out;
  }
};

}  // namespace trailscope::depth_lsd
