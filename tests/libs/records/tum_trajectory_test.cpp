#include "trailscope/records/tum_trajectory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "shared_data.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

TEST(TumTrajectoryTest, ParsesCommentsBlankLinesAndNormalisesQuaternions) {
  std::istringstream in(
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1.5 1 2 3 0 0 0 2\n"
      "  2.0\t-1e-3 +4 5.5 0 0 0.7071067811865476 0.7071067811865476\r\n");
  const Trajectory t = ParseTumTrajectory(in, "traj.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t_ns, 1500000000);
  EXPECT_EQ(t[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(t[0].orientation.w(), 1.0);  // (0 0 0 2) normalised
  EXPECT_EQ(t[1].position, Eigen::Vector3d(-1e-3, 4, 5.5));
  EXPECT_NEAR(t[1].orientation.z(), std::sqrt(0.5), 1e-15);
}

TEST(TumTrajectoryTest, MalformedLinesNameFileAndLine) {
  auto error_of = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      ParseTumTrajectory(in, "traj.txt");
    } catch (const ReadError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error_of("# header\n1 2 3 4 0 0 0 1\n1 2 3\n"),
            "traj.txt:3: expected 8 numbers 't tx ty tz qx qy qz qw', got 3");
  EXPECT_EQ(error_of("1 2 3 4 0 0 0 1 9\n"),
            "traj.txt:1: expected 8 numbers 't tx ty tz qx qy qz qw', got 9");
  EXPECT_EQ(error_of("1 2 x 4 0 0 0 1\n"), "traj.txt:1: 'x' is not a finite number");
  EXPECT_EQ(error_of("1 2 nan 4 0 0 0 1\n"), "traj.txt:1: 'nan' is not a finite number");
  EXPECT_EQ(error_of("\n\n1 2 3 4 0 0 0 0\n"), "traj.txt:3: quaternion has zero length");
  EXPECT_EQ(error_of("1e300 2 3 4 0 0 0 1\n"), "traj.txt:1: '1e300' is not a time in seconds");
  try {
    ReadTumTrajectory("/nonexistent/trajectory.txt");
    FAIL() << "no error";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/trajectory.txt");
    EXPECT_EQ(e.line(), 0);
  }
}

TEST(TumTrajectoryTest, WriteReadRoundTripIsExact) {
  Trajectory t;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.t_ns = 1305031453359684000LL + i * 33333333LL + i % 2;  // odd nanoseconds too
    p.position = Eigen::Vector3d(i / 3.0, -i * 1e-7, 1e5 + i);
    p.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.1 * i + 0.01, Eigen::Vector3d(1, 2, 3).normalized()));
    t.push_back(p);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("trailscope_eval_tum_test_" + std::to_string(::getpid()) + ".txt");
  WriteTumTrajectory(path.string(), t);
  const Trajectory back = ReadTumTrajectory(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, t[i].t_ns);
    EXPECT_EQ(back[i].position, t[i].position);
    // Unit quaternions: the reader's normalisation may move the last bit.
    EXPECT_NEAR(back[i].orientation.angularDistance(t[i].orientation), 0.0, 1e-12);
  }
}

// Issue 22: a Unix-epoch stamp with nanosecond digits is written with all of them and read back to
// the nanosecond (a double keeps ~0.2 us of it, 9 significant digits ten seconds).
TEST(TumTrajectoryTest, UnixEpochStampsKeepEveryNanosecond) {
  StampedPose p;
  p.t_ns = 1403715274312143104LL;  // EuRoC V1_01's first frame
  std::ostringstream out;
  WriteTumPose(out, p);
  EXPECT_EQ(out.str(), "1403715274.312143104 0 0 0 0 0 0 1\n");
  std::istringstream in(out.str() +
                        "1305031229.528748 0 0 0 0 0 0 1\n1.30503123e+09 0 0 0 0 0 0 1\n");
  const Trajectory t = ParseTumTrajectory(in, "traj.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].t_ns, 1403715274312143104LL);
  EXPECT_EQ(t[1].t_ns, 1305031229528748000LL);
  EXPECT_EQ(t[2].t_ns, 1305031230000000000LL);  // an old file's rounded stamp still reads
}

TEST(TumTrajectoryTest, ReadsTheTumRgbdGroundTruth) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("tum_fr1_desk_9frames");
  const Trajectory t = ReadTumTrajectory(
      (trailscope::testing::shared_data("tum_fr1_desk_9frames") / "groundtruth.txt").string());
  EXPECT_GT(t.size(), 2000u);
  for (size_t i = 1; i < t.size(); ++i) ASSERT_GT(t[i].t_ns, t[i - 1].t_ns);
}

}  // namespace
}  // namespace trailscope::records
