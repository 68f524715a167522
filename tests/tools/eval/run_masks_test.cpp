#include "trailscope/eval/run_masks.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "trailscope/records/read_error.h"

namespace trailscope::eval {
namespace {

TEST(RunMasksTest, PathsUseSixDigitSeq) {
  EXPECT_EQ(TrailMaskPath("run", 42), "run/masks/000042_trail.png");
  EXPECT_EQ(ObstacleMaskPath("/tmp/r", 999999), "/tmp/r/masks/999999_obstacles.png");
  EXPECT_THROW(TrailMaskPath("run", -1), std::invalid_argument);
  EXPECT_THROW(TrailMaskPath("run", 1000000), std::invalid_argument);
}

TEST(RunMasksTest, ReadsBinaryMasksAndNamesMissingFiles) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("trailscope_eval_masks_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "masks");
  cv::Mat m(6, 8, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(2, 1, 3, 2)).setTo(255);
  m.at<uchar>(5, 7) = 1;  // any non-zero value is inside
  ASSERT_TRUE(cv::imwrite(TrailMaskPath(dir.string(), 7), m));
  const cv::Mat back = ReadMask(TrailMaskPath(dir.string(), 7));
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(cv::countNonZero(back), 7);
  EXPECT_EQ(back.at<uchar>(5, 7), 255);
  try {
    ReadMask(TrailMaskPath(dir.string(), 8));
    FAIL();
  } catch (const records::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("000008_trail.png: mask file does not exist"),
              std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace trailscope::eval
