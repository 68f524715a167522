#include "trailscope/trailsim/image_effects.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace trailscope::trailsim {

bool has_image_effects(const EffectParams& e) {
  return e.noise_sigma > 0 || e.motion_blur > 0 || e.exposure_variation > 0 || e.jpeg_quality > 0;
}

void apply_image_effects(const Renderer& renderer, const RenderedFrame& frame, cv::Mat* bgr) {
  const World& w = renderer.world();
  ApplyImageEffects(
      renderer, frame, [&w](double t) { return camera_pose_at(w, t); }, bgr);
}

void ApplyImageEffects(const Renderer& renderer, const RenderedFrame& frame,
                       const std::function<Eigen::Isometry3d(double)>& pose_at, cv::Mat* bgr) {
  const World& w = renderer.world();
  const EffectParams& e = w.params.effects;
  if (!has_image_effects(e)) return;
  const double t = frame.t_s;
  if (e.exposure_variation > 0) {
    // Gain in linear light; on gamma-encoded 8-bit values it is a factor gain^(1/2.2).
    const double gain = 1.0 + e.exposure_variation * w.signal(World::kExposure, t);
    bgr->convertTo(*bgr, -1, std::pow(gain, 1.0 / 2.2), 0.0);
  }
  if (e.motion_blur > 0) {
    // One kernel for the whole image: the image motion, during the exposure, of the point seen
    // below the centre (the near ground, which moves most under forward flight).
    const PinholeCamera& cam = renderer.camera();
    const int cu = cam.width / 2, cv_ = cam.height * 17 / 20;
    float z = frame.depth_m.at<float>(cv_, cu);
    if (!(z > 0)) z = 20.f;
    const Eigen::Vector3d Xc((cu - cam.cx) / cam.fx * z, (cv_ - cam.cy) / cam.fy * z, z);
    const Eigen::Vector3d Xw = frame.T_world_cam * Xc;
    const double half = 0.5 * e.motion_blur / w.params.flight.fps;
    auto project = [&](double tt) {
      const Eigen::Vector3d c = pose_at(tt).inverse() * Xw;
      return cv::Point2d(cam.fx * c.x() / c.z() + cam.cx, cam.fy * c.y() / c.z() + cam.cy);
    };
    const cv::Point2d a = project(t - half), b = project(t + half);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len >= 0.05) {
      // Line kernel of length len along the motion, sampled with bilinear splats (sub-pixel
      // lengths still blur a little).
      const int k = 2 * static_cast<int>(std::ceil(len / 2)) + 3;
      cv::Mat kernel = cv::Mat::zeros(k, k, CV_32F);
      const cv::Point2d dir((b.x - a.x) / len, (b.y - a.y) / len);
      const int samples = 4 * k;
      for (int i = 0; i < samples; ++i) {
        const double s = (i / (samples - 1.0) - 0.5) * len;
        const double x = k / 2 + s * dir.x, y = k / 2 + s * dir.y;
        const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
        const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
        kernel.at<float>(y0, x0) += (1 - ax) * (1 - ay);
        kernel.at<float>(y0, x0 + 1) += ax * (1 - ay);
        kernel.at<float>(y0 + 1, x0) += (1 - ax) * ay;
        kernel.at<float>(y0 + 1, x0 + 1) += ax * ay;
      }
      kernel /= cv::sum(kernel)[0];
      cv::filter2D(*bgr, *bgr, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    }
  }
  if (e.noise_sigma > 0) {
    cv::RNG rng(w.seed * 0x9E3779B97F4A7C15ull +
                static_cast<uint64_t>(frame.index) * 2654435761ull + 7);
    cv::Mat noise(bgr->size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, e.noise_sigma);
    cv::Mat wide;
    bgr->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*bgr, CV_8UC3);
  }
  if (e.jpeg_quality > 0) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", *bgr, buf, {cv::IMWRITE_JPEG_QUALITY, e.jpeg_quality});
    *bgr = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
}

}  // namespace trailscope::trailsim
