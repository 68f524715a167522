#include "trailscope/trailsim/photo_sequence.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "trailscope/records/sequence_layout.h"

namespace trailscope::trailsim {

namespace fs = std::filesystem;

bool PhotoSequenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (frames < 1) return fail("frames must be >= 1");
  if (width < 16 || height < 16) return fail("output size must be at least 16x16");
  if (!(window_scale > 0.5 && window_scale <= 1.0)) return fail("window_scale must be in (0.5, 1]");
  if (!(jitter_sigma >= 0 && jitter_sigma < 0.05)) return fail("jitter_sigma must be in [0, 0.05)");
  if (!(jitter_damping >= 0 && jitter_damping < 1)) return fail("jitter_damping must be in [0, 1)");
  if (!(fps > 0)) return fail("fps must be > 0");
  return true;
}

PhotoSequence::PhotoSequence(const cv::Mat& photo, const cv::Mat& mask,
                             const PhotoSequenceOptions& options, uint64_t seed)
    : opt_(options) {
  std::string err;
  if (!options.IsValid(&err)) throw std::invalid_argument("PhotoSequence: " + err);
  if (photo.empty() || photo.type() != CV_8UC3)
    throw std::invalid_argument("PhotoSequence: need a non-empty 8-bit colour photo");
  if (!mask.empty() && (mask.size() != photo.size() || mask.type() != CV_8U))
    throw std::invalid_argument("PhotoSequence: mask must be CV_8U of the photo's size");
  // Largest window with the output's aspect (4:3 for 640x480), centred, scaled to 92%.
  const double aspect = static_cast<double>(opt_.width) / opt_.height;
  double ww = photo.cols, wh = photo.cols / aspect;
  if (wh > photo.rows) wh = photo.rows, ww = photo.rows * aspect;
  const double cw = ww * opt_.window_scale, ch = wh * opt_.window_scale;
  scale_ = opt_.width / cw;
  photo_size_ = photo.size();
  centre_ = cv::Point2d((photo.cols - 1) / 2.0, (photo.rows - 1) / 2.0);
  // Damped random walk of the window, kept inside the full 4:3 window.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nx(0.0, opt_.jitter_sigma * cw), ny(0.0, opt_.jitter_sigma * ch);
  const double mx = (ww - cw) / 2, my = (wh - ch) / 2;
  cv::Point2d o(0, 0);
  for (int i = 0; i < opt_.frames; ++i) {
    o.x = std::clamp(opt_.jitter_damping * o.x + nx(rng), -mx, mx);
    o.y = std::clamp(opt_.jitter_damping * o.y + ny(rng), -my, my);
    offsets_.push_back(o);
  }
  // Area-downsample once so that the per-frame bilinear shift does not alias.
  const cv::Size small(std::max(1, cvRound(photo.cols * scale_)),
                       std::max(1, cvRound(photo.rows * scale_)));
  const int interp = scale_ < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::resize(photo, photo_small_, small, 0, 0, interp);
  if (!mask.empty()) cv::resize(mask, mask_small_, small, 0, 0, interp);
}

void PhotoSequence::frame(int i, cv::Mat* bgr, cv::Mat* mask) const {
  const cv::Point2d off = offsets_.at(static_cast<size_t>(i));
  // Output pixel x samples the small photo at cxs + (x - (W - 1) / 2) * k, where k maps output
  // pixels to small-photo pixels (about 1) and cxs is the window centre in small-photo pixels.
  const double sx = static_cast<double>(photo_small_.cols) / photo_size_.width;
  const double sy = static_cast<double>(photo_small_.rows) / photo_size_.height;
  const double kx = sx / scale_, ky = sy / scale_;
  const double cxs = (centre_.x + off.x + 0.5) * sx - 0.5,
               cys = (centre_.y + off.y + 0.5) * sy - 0.5;
  cv::Matx23d M(kx, 0, cxs - kx * (opt_.width - 1) / 2.0, 0, ky,
                cys - ky * (opt_.height - 1) / 2.0);
  const cv::Size out(opt_.width, opt_.height);
  cv::warpAffine(photo_small_, *bgr, M, out, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REFLECT);
  if (mask) {
    if (mask_small_.empty()) {
      mask->release();
    } else {
      cv::Mat m;
      cv::warpAffine(mask_small_, m, M, out, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                     cv::BORDER_REFLECT);
      cv::threshold(m, *mask, 127, 255, cv::THRESH_BINARY);
    }
  }
}

PinholeCamera PhotoSequence::camera() const {
  PinholeCamera c = camera_for_size(opt_.width, opt_.height);
  return c;
}

WriteSummary write_photo_sequence(const std::string& photo_path, const std::string& mask_path,
                                  const std::string& dir, uint64_t seed,
                                  const PhotoSequenceOptions& options,
                                  const std::function<void(int, int)>& progress) {
  WriteSummary sum;
  std::string err;
  if (!options.IsValid(&err)) {
    sum.reason = "photo sequence options: " + err;
    return sum;
  }
  const cv::Mat photo = cv::imread(photo_path, cv::IMREAD_COLOR);
  if (photo.empty()) {
    sum.reason = "cannot read photo " + photo_path;
    return sum;
  }
  cv::Mat mask;
  if (!mask_path.empty()) {
    mask = cv::imread(mask_path, cv::IMREAD_GRAYSCALE);
    if (mask.empty()) {
      sum.reason = "cannot read mask " + mask_path;
      return sum;
    }
    if (mask.size() != photo.size()) {
      sum.reason = "mask " + mask_path + " is not the photo's size";
      return sum;
    }
  }
  const PhotoSequence seq(photo, mask, options, seed);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / records::kSequenceRgbFolder, ec);
  if (!mask.empty()) fs::create_directories(fs::path(dir) / records::kSequenceTrailMaskFolder, ec);
  if (ec) {
    sum.reason = "cannot create folders in " + dir + ": " + ec.message();
    return sum;
  }
  const fs::path root(dir);
  std::ofstream(root / records::kSequenceCameraFile) << camera_info_yaml(seq.camera(), "photo");
  {
    std::ofstream sc(root / records::kSequenceScenarioFile);
    sc << "trailsim: 1\ntype: photo\nscenario: photo\nphoto: \"" << photo_path << "\"\nmask: \""
       << mask_path << "\"\nseed: " << seed << "\nframes: " << options.frames
       << "\nwidth: " << options.width << "\nheight: " << options.height
       << "\nwindow_scale: " << options.window_scale << "\njitter_sigma: " << options.jitter_sigma
       << "\njitter_damping: " << options.jitter_damping << "\nfps: " << options.fps << "\n";
  }
  std::ofstream times(root / records::kSequenceTimesFile);
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
  cv::Mat bgr, m;
  for (int i = 0; i < seq.size(); ++i) {
    seq.frame(i, &bgr, &m);
    bool ok =
        cv::imwrite(records::SequenceFramePath(dir, records::kSequenceRgbFolder, i), bgr, png);
    if (!m.empty())
      ok = ok && cv::imwrite(records::SequenceFramePath(dir, records::kSequenceTrailMaskFolder, i),
                             m, png);
    times << records::SequenceTimeLine(i / options.fps) << "\n";
    if (!ok || !times) {
      sum.reason = "cannot write frame " + std::to_string(i) + " into " + dir;
      return sum;
    }
    sum.frames = i + 1;
    if (progress) progress(i + 1, seq.size());
  }
  return sum;
}

}  // namespace trailscope::trailsim
