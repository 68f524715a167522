#include "trailscope/depth_sfm/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/video/tracking.hpp>
#include <stdexcept>

namespace trailscope::depth_sfm {

FeatureTracker::FeatureTracker(const FeatureOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

Pyramid FeatureTracker::BuildPyramid(const cv::Mat& grey) const {
  Pyramid p;
  // With derivatives: without them calcOpticalFlowPyrLK recomputes Scharr derivatives of the whole
  // previous image at every level on every call (twice per frame with the forward-backward check);
  // stored once here, each frame's derivatives are computed once and used by both directions.
  cv::buildOpticalFlowPyramid(grey, p.levels,
                              cv::Size(options_.klt_window_px, options_.klt_window_px),
                              options_.klt_pyramid_levels, /*withDerivatives=*/true);
  return p;
}

void FeatureTracker::Track(const Pyramid& previous, const Pyramid& current,
                           const std::vector<cv::Point2f>& prev,
                           const std::vector<cv::Point2f>& predicted,
                           std::vector<cv::Point2f>* next, std::vector<unsigned char>* ok) const {
  next->clear();
  ok->assign(prev.size(), 0);
  if (prev.empty() || previous.empty() || current.empty()) return;
  const cv::Size win(options_.klt_window_px, options_.klt_window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  options_.klt_max_iterations, options_.klt_epsilon);
  int flags = 0;
  if (predicted.size() == prev.size()) {
    *next = predicted;
    flags |= cv::OPTFLOW_USE_INITIAL_FLOW;
  }
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(previous.levels, current.levels, prev, *next, status, err, win,
                           options_.klt_pyramid_levels, criteria, flags, options_.klt_min_eigen);
  const cv::Size size = current.levels[0].size();
  const float border = 1.0f;  // a track must stay inside the image to be used for geometry
  for (size_t i = 0; i < prev.size(); ++i) {
    const cv::Point2f& p = (*next)[i];
    (*ok)[i] = status[i] && p.x >= border && p.y >= border && p.x < size.width - 1 - border &&
               p.y < size.height - 1 - border;
  }
  if (!options_.forward_backward_check) return;
  std::vector<cv::Point2f> fwd, back;
  std::vector<size_t> index;
  for (size_t i = 0; i < prev.size(); ++i) {
    if (!(*ok)[i]) continue;
    fwd.push_back((*next)[i]);
    back.push_back(prev[i]);
    index.push_back(i);
  }
  if (fwd.empty()) return;
  std::vector<unsigned char> status_back;
  cv::calcOpticalFlowPyrLK(current.levels, previous.levels, fwd, back, status_back, err, win,
                           options_.klt_pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW,
                           options_.klt_min_eigen);
  const double max_fb2 = options_.max_forward_backward_px * options_.max_forward_backward_px;
  for (size_t k = 0; k < index.size(); ++k) {
    const cv::Point2f d = back[k] - prev[index[k]];
    if (!status_back[k] || d.dot(d) > max_fb2) (*ok)[index[k]] = 0;
  }
}

std::vector<cv::Point2f> FeatureTracker::Detect(const cv::Mat& grey,
                                                const std::vector<cv::Point2f>& existing) const {
  const int cols = options_.grid_cols, rows = options_.grid_rows;
  const int cells = cols * rows;
  const int per_cell = (options_.max_features + cells - 1) / cells;
  const double cell_w = static_cast<double>(grey.cols) / cols;
  const double cell_h = static_cast<double>(grey.rows) / rows;
  auto cell_of = [&](const cv::Point2f& p) {
    const int cx = std::clamp(static_cast<int>(p.x / cell_w), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(p.y / cell_h), 0, rows - 1);
    return cy * cols + cx;
  };
  // Occupancy: a coarse grid of min_distance cells holding accepted points, to test spacing fast.
  const double md = std::max(1.0, options_.min_distance_px);
  const int occ_cols = static_cast<int>(std::ceil(grey.cols / md)) + 1;
  const int occ_rows = static_cast<int>(std::ceil(grey.rows / md)) + 1;
  std::vector<std::vector<cv::Point2f>> occupancy(static_cast<size_t>(occ_cols) * occ_rows);
  auto occ_index = [&](const cv::Point2f& p) {
    return std::clamp(static_cast<int>(p.y / md), 0, occ_rows - 1) * occ_cols +
           std::clamp(static_cast<int>(p.x / md), 0, occ_cols - 1);
  };
  const double md2 = options_.min_distance_px * options_.min_distance_px;
  auto far_enough = [&](const cv::Point2f& p) {
    const int ox = std::clamp(static_cast<int>(p.x / md), 0, occ_cols - 1);
    const int oy = std::clamp(static_cast<int>(p.y / md), 0, occ_rows - 1);
    for (int y = std::max(0, oy - 1); y <= std::min(occ_rows - 1, oy + 1); ++y)
      for (int x = std::max(0, ox - 1); x <= std::min(occ_cols - 1, ox + 1); ++x)
        for (const cv::Point2f& q : occupancy[y * occ_cols + x]) {
          const cv::Point2f d = p - q;
          if (d.dot(d) < md2) return false;
        }
    return true;
  };
  std::vector<int> count(cells, 0);
  for (const cv::Point2f& p : existing) {
    ++count[cell_of(p)];
    occupancy[occ_index(p)].push_back(p);
  }

  const int b = options_.border_px;
  auto detect_in = [&](const cv::Rect& roi, int threshold) {
    std::vector<cv::KeyPoint> kps;
    cv::FAST(grey(roi), kps, threshold, /*nonmaxSuppression=*/true);
    for (auto& k : kps) k.pt += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    // Strongest first; ties broken by position so the order never depends on the sort's
    // implementation (determinism).
    std::sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& c) {
      if (a.response != c.response) return a.response > c.response;
      if (a.pt.y != c.pt.y) return a.pt.y < c.pt.y;
      return a.pt.x < c.pt.x;
    });
    return kps;
  };
  const cv::Rect inner(b, b, grey.cols - 2 * b, grey.rows - 2 * b);
  std::vector<cv::Point2f> out;
  if (inner.width <= 6 || inner.height <= 6) return out;
  // One FAST pass over the whole image at the main threshold, distributed to cells.
  std::vector<std::vector<cv::KeyPoint>> by_cell(cells);
  for (const cv::KeyPoint& k : detect_in(inner, options_.fast_threshold))
    by_cell[cell_of(k.pt)].push_back(k);
  for (int c = 0; c < cells; ++c) {
    if (count[c] >= per_cell) continue;
    std::vector<cv::KeyPoint>* candidates = &by_cell[c];
    std::vector<cv::KeyPoint> low;
    if (candidates->empty() && options_.fast_min_threshold < options_.fast_threshold) {
      // Low-contrast cell: retry with the low threshold inside it (ROI grown by FAST's radius).
      const int x0 = static_cast<int>((c % cols) * cell_w),
                y0 = static_cast<int>((c / cols) * cell_h);
      const int x1 = static_cast<int>((c % cols + 1) * cell_w),
                y1 = static_cast<int>((c / cols + 1) * cell_h);
      const cv::Rect roi = cv::Rect(x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6) & inner;
      if (roi.width > 6 && roi.height > 6) {
        for (const cv::KeyPoint& k : detect_in(roi, options_.fast_min_threshold))
          if (cell_of(k.pt) == c) low.push_back(k);
      }
      candidates = &low;
    }
    for (const cv::KeyPoint& k : *candidates) {
      if (count[c] >= per_cell) break;
      if (!far_enough(k.pt)) continue;
      out.push_back(k.pt);
      occupancy[occ_index(k.pt)].push_back(k.pt);
      ++count[c];
    }
  }
  return out;
}

}  // namespace trailscope::depth_sfm
