#include "trailscope/depth_lsd/tracking_reference.h"

#include <cmath>
#include <limits>

namespace trailscope::depth_lsd {

std::shared_ptr<const TrackingReference> BuildTrackingReference(int keyframe_id,
                                                                const PinholeCamera& K,
                                                                const ImagePyramid& keyframe,
                                                                const DepthMap& depth,
                                                                int finest_level) {
  auto ref = std::make_shared<TrackingReference>();
  ref->keyframe_id = keyframe_id;
  ref->K = K;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Level 0 from the smoothed hypotheses.
  ref->idepth[0] = depth.IdepthImage(true);
  ref->var[0] = depth.VarianceImage(true);
  for (int l = 1; l < kPyramidLevels; ++l) {
    const cv::Mat& si = ref->idepth[l - 1];
    const cv::Mat& sv = ref->var[l - 1];
    cv::Mat di(si.rows / 2, si.cols / 2, CV_32F), dv(si.rows / 2, si.cols / 2, CV_32F);
    for (int y = 0; y < di.rows; ++y) {
      for (int x = 0; x < di.cols; ++x) {
        float sw = 0, swd = 0;
        int n = 0;
        for (int k = 0; k < 4; ++k) {
          const int yy = 2 * y + k / 2, xx = 2 * x + k % 2;
          const float id = si.at<float>(yy, xx);
          if (std::isnan(id)) continue;
          const float w = 1.f / sv.at<float>(yy, xx);
          sw += w, swd += w * id, ++n;
        }
        if (n == 0) {
          di.at<float>(y, x) = nan, dv.at<float>(y, x) = nan;
        } else {
          di.at<float>(y, x) = swd / sw;
          dv.at<float>(y, x) = 1.f / sw;
        }
      }
    }
    ref->idepth[l] = di, ref->var[l] = dv;
  }
  for (int l = 0; l < kPyramidLevels; ++l) {
    ref->igg[l] = keyframe.igg[l];
    if (l < finest_level) continue;  // not tracked on: skip the point list
    const PinholeCamera Kl = AtLevel(K, l);
    const float fxi = static_cast<float>(1.0 / Kl.fx), fyi = static_cast<float>(1.0 / Kl.fy);
    const float cx = static_cast<float>(Kl.cx), cy = static_cast<float>(Kl.cy);
    auto& pts = ref->points[l];
    pts.reserve(static_cast<size_t>(Kl.width) * Kl.height / 4);
    const cv::Mat& di = ref->idepth[l];
    const cv::Mat& dv = ref->var[l];
    const cv::Mat& img = keyframe.image[l];
    for (int y = 1; y < di.rows - 1; ++y) {
      for (int x = 1; x < di.cols - 1; ++x) {
        const float id = di.at<float>(y, x);
        if (!(id > 0.f)) continue;
        const float z = 1.f / id;
        pts.push_back({(x - cx) * fxi * z, (y - cy) * fyi * z, z, img.at<float>(y, x), id,
                       dv.at<float>(y, x)});
      }
    }
    auto& a = ref->arrays[l];
    for (auto* v : {&a.x, &a.y, &a.z, &a.intensity, &a.var}) v->reserve(pts.size());
    for (const ReferencePoint& p : pts) {
      a.x.push_back(p.x), a.y.push_back(p.y), a.z.push_back(p.z);
      a.intensity.push_back(p.intensity), a.var.push_back(p.var);
    }
  }
  return ref;
}

}  // namespace trailscope::depth_lsd
