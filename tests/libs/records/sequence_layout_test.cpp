// The trailsim sequence layout: names, the exact spelling of each text file's lines, and the rows
// reader's errors.
#include "trailscope/records/sequence_layout.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "trailscope/records/tum_trajectory.h"

namespace trailscope::records {
namespace {

namespace fs = std::filesystem;

TEST(SequenceLayout, FrameNamesHaveSixDigitsUnderTheirFolder) {
  EXPECT_EQ(SequenceFrameName(0), "000000.png");
  EXPECT_EQ(SequenceFrameName(42), "000042.png");
  EXPECT_EQ(SequenceFramePath("seq", kSequenceRgbFolder, 7), "seq/rgb/000007.png");
  EXPECT_EQ(SequenceFramePath("/a/b", kSequenceObstacleMaskFolder, 123456),
            "/a/b/obstacle_mask/123456.png");
}

TEST(SequenceLayout, GroundTruthLineIsTumWithFixedDecimalsAndOneQuaternionSign) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(SequenceGroundTruthLine(0.5, T),
            "0.500000 1.000000000 2.000000000 3.000000000 0.000000000 "
            "0.000000000 0.000000000 1.000000000");
  // A half turn about z: Eigen may give w = -0 or a negative w; the line has w >= 0 and reads back
  // through the TUM reader as the same rotation.
  T.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::string line = SequenceGroundTruthLine(2.25, T);
  std::istringstream in(line + "\n");
  const Trajectory back = ParseTumTrajectory(in, "line");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].t_ns, 2250000000);
  EXPECT_GE(back[0].orientation.w(), 0.0);
  EXPECT_LT((back[0].orientation.toRotationMatrix() - T.linear()).norm(), 1e-8);
  EXPECT_LT((back[0].position - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(SequenceLayout, TimeAndGroundLines) {
  EXPECT_EQ(SequenceTimeLine(0.02), "0.020000");
  EXPECT_EQ(SequenceTimeLine(5.9999996), "6.000000");
  GroundPlane plane;
  plane.n = Eigen::Vector3d(0, -1, 0), plane.d = 1.5;
  EXPECT_EQ(SequenceGroundLine(0.5, plane, 0.1, -0.2),
            "0.500000 0.000000000 -1.000000000 0.000000000 1.500000000 0.100000000 "
            "-0.200000000");
}

TEST(SequenceLayout, RowsSkipCommentsAndBlankLinesAndNameABadLine) {
  const fs::path p =
      fs::temp_directory_path() / ("records_rows_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(p) << "# header\n1 2.5\n\n3\n";
  const auto rows = ReadSequenceRows(p.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<double>{1, 2.5}));
  EXPECT_EQ(rows[1], (std::vector<double>{3}));
  std::ofstream(p) << "# header\n1 2\n3 x\n";
  try {
    ReadSequenceRows(p.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ":3: not a number");
  }
  fs::remove(p);
  try {
    ReadSequenceRows(p.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open " + p.string());
  }
}

}  // namespace
}  // namespace trailscope::records
