#include "trailscope/trailsim/photo_sequence.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "shared_data.h"
#include "trailscope/trailsim/sequence_reader.h"

namespace sim = trailscope::trailsim;
namespace fs = std::filesystem;

namespace {

// A photo whose red channel marks the "trail", so the mask can be checked against the pixels.
void synthetic(cv::Mat* photo, cv::Mat* mask) {
  *photo = cv::Mat(900, 1500, CV_8UC3, cv::Scalar(40, 120, 30));
  cv::randu(*photo, cv::Scalar(0, 60, 0), cv::Scalar(80, 160, 60));
  *mask = cv::Mat::zeros(900, 1500, CV_8U);
  const std::vector<cv::Point> poly = {{600, 900}, {900, 900}, {800, 300}, {740, 300}};
  cv::fillConvexPoly(*mask, poly, 255);
  photo->setTo(cv::Scalar(0, 0, 255), *mask);
}

}  // namespace

TEST(PhotoSequence, CropsJitterAndMaskFollowsTheImage) {
  cv::Mat photo, mask;
  synthetic(&photo, &mask);
  sim::PhotoSequenceOptions opt;
  opt.frames = 60;
  const sim::PhotoSequence seq(photo, mask, opt, 3);
  ASSERT_EQ(seq.size(), 60);
  const auto cam = seq.camera();
  EXPECT_DOUBLE_EQ(cam.fx, 500);
  EXPECT_DOUBLE_EQ(cam.cx, 320);
  EXPECT_DOUBLE_EQ(cam.cy, 240);
  // Largest 4:3 window of 1500x900 is 1200x900; 92% of it is 1104x828; offsets stay inside.
  double sum2 = 0, corr = 0;
  for (int i = 0; i < seq.size(); ++i) {
    const cv::Point2d o = seq.offset(i);
    EXPECT_LE(std::abs(o.x), 48.0 + 1e-9);
    EXPECT_LE(std::abs(o.y), 36.0 + 1e-9);
    sum2 += o.x * o.x;
    if (i) corr += o.x * seq.offset(i - 1).x;
  }
  const double rms = std::sqrt(sum2 / seq.size());
  EXPECT_GT(rms, 0.3 * 0.004 * 1104);  // moves (stationary std is sigma / 0.6 ~ 7 px)
  EXPECT_LT(rms, 4 * 0.004 * 1104 / 0.6);
  EXPECT_GT(corr, 0);  // damped walk: consecutive offsets correlate
  cv::Mat a, ma, b, mb;
  seq.frame(10, &a, &ma);
  seq.frame(11, &b, &mb);
  EXPECT_EQ(a.size(), cv::Size(640, 480));
  EXPECT_EQ(ma.size(), cv::Size(640, 480));
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0);  // it moves
  // Red pixels are exactly where the mask is (up to the blended boundary).
  cv::Mat red;
  cv::inRange(a, cv::Scalar(0, 0, 200), cv::Scalar(40, 40, 255), red);
  cv::Mat x;
  cv::bitwise_xor(red, ma, x);
  EXPECT_LT(cv::countNonZero(x), 0.05 * cv::countNonZero(ma));
  EXPECT_GT(cv::countNonZero(ma), 10000);
  // Same seed, same frames.
  const sim::PhotoSequence again(photo, mask, opt, 3);
  cv::Mat a2, ma2;
  again.frame(10, &a2, &ma2);
  EXPECT_EQ(cv::norm(a, a2, cv::NORM_INF), 0);
}

TEST(PhotoSequence, RejectsBadInput) {
  cv::Mat photo, mask;
  synthetic(&photo, &mask);
  sim::PhotoSequenceOptions opt;
  EXPECT_THROW(sim::PhotoSequence(cv::Mat(), cv::Mat(), opt, 1), std::invalid_argument);
  EXPECT_THROW(sim::PhotoSequence(photo, cv::Mat::zeros(10, 10, CV_8U), opt, 1),
               std::invalid_argument);
  opt.window_scale = 1.5;
  EXPECT_THROW(sim::PhotoSequence(photo, mask, opt, 1), std::invalid_argument);
}

TEST(PhotoSequence, WritesTheFolderLayoutForARealTrailPhoto) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("trail_images");
  const fs::path data = trailscope::testing::shared_data("trail_images");
  const fs::path dir = fs::temp_directory_path() / ("trailsim_photo_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  sim::PhotoSequenceOptions opt;
  opt.frames = 5;
  const auto sum = sim::write_photo_sequence(
      (data / "trail_0.jpg").string(), (data / "trail_0_trail.png").string(), dir.string(), 9, opt);
  ASSERT_TRUE(sum.ok()) << sum.reason;
  const sim::SequenceReader r(dir.string());
  EXPECT_EQ(r.size(), 5);
  EXPECT_EQ(r.scenario_name(), "photo");
  EXPECT_TRUE(r.has_trail_mask());
  EXPECT_FALSE(r.has_depth());
  EXPECT_FALSE(r.has_poses());
  EXPECT_EQ(r.load_bgr(4).size(), cv::Size(640, 480));
  EXPECT_GT(cv::countNonZero(r.load_trail_mask(0)), 1000);
  EXPECT_DOUBLE_EQ(r.camera().fx, 500);
  EXPECT_THROW(r.pose(0), std::runtime_error);
  // trail_8 has an empty mask: a negative example stays empty.
  const fs::path dir8 = dir.string() + "_8";
  ASSERT_TRUE(sim::write_photo_sequence((data / "trail_8.jpg").string(),
                                        (data / "trail_8_trail.png").string(), dir8.string(), 9,
                                        opt)
                  .ok());
  EXPECT_EQ(cv::countNonZero(sim::SequenceReader(dir8.string()).load_trail_mask(2)), 0);
  fs::remove_all(dir);
  fs::remove_all(dir8);
}
