#include "trailscope/trailsim/image_effects.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace sim = trailscope::trailsim;

namespace {

struct Fixture {
  sim::World world;
  trailscope::PinholeCamera cam = sim::camera_for_size(160, 120);
  explicit Fixture(const sim::EffectParams& e) {
    auto p = sim::scenario_by_name("straight");
    p.effects = e;
    world = sim::make_world(p, 5, 20);
  }
};

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

}  // namespace

TEST(ImageEffects, NoEffectsLeaveTheImageUntouched) {
  Fixture fx(sim::EffectParams{});
  const sim::Renderer r(fx.world, fx.cam);
  auto f = r.render(2);
  cv::Mat img = f.bgr.clone();
  EXPECT_FALSE(sim::has_image_effects(fx.world.params.effects));
  sim::apply_image_effects(r, f, &img);
  EXPECT_EQ(cv::norm(img, f.bgr, cv::NORM_INF), 0);
}

TEST(ImageEffects, NoiseHasTheRequestedSigmaAndIsSeeded) {
  sim::EffectParams e;
  e.noise_sigma = 4.0;
  Fixture fx(e);
  const sim::Renderer r(fx.world, fx.cam);
  const auto f = r.render(2);
  cv::Mat a = f.bgr.clone(), b = f.bgr.clone();
  sim::apply_image_effects(r, f, &a);
  sim::apply_image_effects(r, f, &b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);  // deterministic
  cv::Mat d;
  cv::subtract(a, f.bgr, d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 4.0, 0.6);  // clipping at 0/255 lowers it slightly
  auto f3 = r.render(3);
  cv::Mat c = f3.bgr.clone();
  sim::apply_image_effects(r, f3, &c);
  cv::Mat d3;
  cv::subtract(c, f3.bgr, d3, cv::noArray(), CV_32F);
  EXPECT_GT(cv::norm(d3, d, cv::NORM_L1), 0);  // another frame, other noise
}

TEST(ImageEffects, ExposureBlurAndJpegChangeTheImage) {
  for (int which = 0; which < 3; ++which) {
    sim::EffectParams e;
    if (which == 0) e.exposure_variation = 0.5;
    if (which == 1) e.motion_blur = 1.0;
    if (which == 2) e.jpeg_quality = 20;
    Fixture fx(e);
    const sim::Renderer r(fx.world, fx.cam);
    const auto f = r.render(10);
    cv::Mat img = f.bgr.clone();
    sim::apply_image_effects(r, f, &img);
    EXPECT_EQ(img.size(), f.bgr.size());
    EXPECT_EQ(img.type(), CV_8UC3);
    EXPECT_GT(mean_abs_diff(img, f.bgr), which == 1 ? 0.1 : 0.3) << "effect " << which;
    if (which == 1) {  // blur lowers the gradient energy
      cv::Mat g0, g1, l0, l1;
      cv::cvtColor(f.bgr, g0, cv::COLOR_BGR2GRAY);
      cv::cvtColor(img, g1, cv::COLOR_BGR2GRAY);
      cv::Laplacian(g0, l0, CV_32F);
      cv::Laplacian(g1, l1, CV_32F);
      EXPECT_LT(cv::norm(l1), cv::norm(l0));
    }
  }
}
