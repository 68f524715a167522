// Sequence tests of SparseSfm on a synthetic corridor flight with exact poses and depth:
// accuracy (ATE after Sim(3), point depth), keyframe output contract, determinism, isolation.
#include "trailscope/depth_sfm/sparse_sfm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "synthetic_flight.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_sfm {
namespace {

constexpr int kFrames = 150;

const std::vector<Eigen::Isometry3d>& Poses() {
  static const std::vector<Eigen::Isometry3d> p = testing::CorridorFlight(kFrames);
  return p;
}
const std::vector<cv::Mat>& Images() {
  static const std::vector<cv::Mat> frames = testing::RenderFlightGrey(Poses());
  return frames;
}

struct RunLog {
  std::vector<FrameResult> frames;
  std::map<int64_t, KeyframeSnapshot> latest;  // newest revision per keyframe
  std::vector<KeyframeSnapshot> all;
};

void Record(RunLog* log, FrameResult r) {
  for (const KeyframeSnapshot& k : r.keyframes) {
    log->latest[k.id] = k;
    log->all.push_back(k);
  }
  log->frames.push_back(std::move(r));
}

RunLog RunSfm(uint64_t seed, int frames = kFrames, const SfmOptions& options = SfmOptions()) {
  SparseSfm sfm(options, testing::IntrinsicsOf(testing::Pinhole()), seed);
  RunLog log;
  for (int i = 0; i < frames; ++i) Record(&log, sfm.Process(Images()[i], i * 33333333LL, i));
  for (KeyframeSnapshot& k : sfm.Finish()) {
    log.latest[k.id] = k;
    log.all.push_back(k);
  }
  return log;
}

const RunLog& ReferenceRun() {
  static const RunLog log = RunSfm(7);
  return log;
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;  // NaN-safe bitwise compare
}

void ExpectIdentical(const RunLog& a, const RunLog& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const FrameResult &x = a.frames[i], &y = b.frames[i];
    ASSERT_EQ(x.state, y.state) << "frame " << i;
    ASSERT_EQ(x.is_new_keyframe, y.is_new_keyframe) << "frame " << i;
    ASSERT_EQ(x.T_world_cam.t, y.T_world_cam.t) << "frame " << i;
    ASSERT_EQ(x.T_world_cam.q.coeffs(), y.T_world_cam.q.coeffs()) << "frame " << i;
  }
  ASSERT_EQ(a.all.size(), b.all.size());
  for (size_t i = 0; i < a.all.size(); ++i) {
    ASSERT_EQ(a.all[i].id, b.all[i].id);
    ASSERT_EQ(a.all[i].revision, b.all[i].revision);
    ASSERT_TRUE(SameMat(a.all[i].inverse_depth, b.all[i].inverse_depth))
        << "keyframe " << a.all[i].id;
    ASSERT_TRUE(SameMat(a.all[i].variance, b.all[i].variance)) << "keyframe " << a.all[i].id;
  }
}

// Revisions count 0, 1, 2, ... per keyframe, none after the final one, every keyframe ends final,
// and bundle adjustment re-emitted at least one keyframe.
void ExpectKeyframeContract(const RunLog& log) {
  std::map<int64_t, int> last_revision;
  std::map<int64_t, bool> finalised;
  for (const KeyframeSnapshot& k : log.all) {
    auto it = last_revision.find(k.id);
    EXPECT_EQ(k.revision, it == last_revision.end() ? 0 : it->second + 1) << "keyframe " << k.id;
    EXPECT_FALSE(finalised[k.id]) << "revision after final, keyframe " << k.id;
    last_revision[k.id] = k.revision;
    finalised[k.id] = k.final;
  }
  for (const auto& [id, f] : finalised) EXPECT_TRUE(f) << "keyframe " << id << " never final";
  int revised = 0;
  for (const auto& [id, r] : last_revision) revised += r > 0;
  EXPECT_GT(revised, 0) << "bundle adjustment never re-emitted a keyframe";
  int new_kf = 0;
  for (const FrameResult& r : log.frames) new_kf += r.is_new_keyframe;
  EXPECT_GE(new_kf, 5);
}

// One 150-frame run per test process (gtest_discover_tests runs each test alone): accuracy and
// the keyframe contract on the same run.
TEST(SparseSfm, CorridorFlightAccuracyAndKeyframeContract) {
  const RunLog& log = ReferenceRun();
  int first_ok = -1, lost = 0;
  std::vector<Eigen::Vector3d> est, gt;
  for (const FrameResult& r : log.frames) {
    if (r.state == TrackingState::kOk && first_ok < 0) first_ok = r.seq;
    if (first_ok >= 0 && r.state != TrackingState::kOk) ++lost;
    if (r.state == TrackingState::kOk) {
      est.push_back(r.T_world_cam.t);
      gt.push_back(Poses()[r.seq].translation());
    }
  }
  StageTimings sum;
  for (const FrameResult& r : log.frames) {
    sum.tracking_ms += r.timings.tracking_ms, sum.pose_ms += r.timings.pose_ms;
    sum.mapping_ms += r.timings.mapping_ms, sum.ba_ms += r.timings.ba_ms;
    sum.total_ms += r.timings.total_ms, sum.pyramid_ms += r.timings.pyramid_ms;
  }
  std::printf(
      "[ corridor ] total ms/frame %.2f (pyramid %.2f, klt %.2f, pose %.2f, mapping %.2f, "
      "ba %.2f)\n",
      sum.total_ms / kFrames, sum.pyramid_ms / kFrames, sum.tracking_ms / kFrames,
      sum.pose_ms / kFrames, sum.mapping_ms / kFrames, sum.ba_ms / kFrames);
  ASSERT_GE(first_ok, 0) << "never initialised";
  EXPECT_LE(first_ok, 20) << "initialisation took too long";
  EXPECT_EQ(lost, 0) << "tracking lost after initialisation";
  ASSERT_EQ(log.frames.back().map_id, 0) << "the map was re-initialised";
  const eval::AteResult a = eval::AteOfPositions(est, gt);
  ASSERT_TRUE(a.valid);
  const double ate_fraction = a.error.rmse / a.gt_path_length;
  std::printf("[ corridor ] frames ok %zu/%d, ATE %.4f m over %.3f m = %.3f%%, scale %.4f\n",
              est.size(), kFrames, a.error.rmse, a.gt_path_length, 100 * ate_fraction,
              a.alignment.scale);
  EXPECT_LE(ate_fraction, 0.02);

  // Depth of every keyframe point (latest revision) against the rendered depth, after the scale.
  std::vector<double> rel;
  std::vector<std::pair<double, double>> depth_sigma;  // (true depth, relative sigma of 1/z)
  std::vector<int> per_kf;
  for (const auto& [id, k] : log.latest) {
    ASSERT_EQ(k.density, DepthDensity::kSparse);
    ASSERT_EQ(k.inverse_depth.type(), CV_32F);
    ASSERT_EQ(k.variance.size(), k.inverse_depth.size());
    ASSERT_EQ(k.grey.size(), k.inverse_depth.size());
    const cv::Mat depth = testing::RenderDepth(Poses()[k.seq]);
    int n = 0;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        const float id_est = k.inverse_depth.at<float>(v, u);
        if (std::isnan(id_est)) {
          EXPECT_TRUE(std::isnan(k.variance.at<float>(v, u)));
          continue;
        }
        ++n;
        EXPECT_GT(id_est, 0.f);
        EXPECT_GT(k.variance.at<float>(v, u), 0.f);
        const float z = depth.at<float>(v, u);
        if (std::isnan(z)) continue;
        rel.push_back(std::abs(a.alignment.scale / id_est - z) / z);
        depth_sigma.emplace_back(z, std::sqrt(k.variance.at<float>(v, u)) / id_est);
      }
    EXPECT_EQ(n, k.points);
    per_kf.push_back(n);
  }
  ASSERT_FALSE(rel.empty());
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  const double med = rel[rel.size() / 2];
  std::sort(per_kf.begin(), per_kf.end());
  std::printf(
      "[ corridor ] keyframes %zu, points per keyframe min %d median %d max %d, "
      "depth median rel. error %.3f%% over %zu points\n",
      log.latest.size(), per_kf.front(), per_kf[per_kf.size() / 2], per_kf.back(), 100 * med,
      rel.size());
  EXPECT_LE(med, 0.05);
  EXPECT_GE(per_kf[per_kf.size() / 2], 50);
  // Reported, not asserted: the errors above are dominated by the half-pixel rounding of feature
  // positions onto the pixel grid (~0.5% per half pixel on the slanted floor), so they cannot
  // validate the variance here; bundle_adjustment_test checks it against Monte Carlo.
  std::sort(depth_sigma.begin(), depth_sigma.end());
  std::printf("[ corridor ] relative inverse-depth sigma: nearest point %.3f%%, farthest %.3f%%\n",
              100 * depth_sigma.front().second, 100 * depth_sigma.back().second);
  ExpectKeyframeContract(log);
}

// Bit-identical results from the same seed (40 frames: initialisation and several keyframes with
// bundle adjustment).
TEST(SparseSfm, SameSeedSameOutput) { ExpectIdentical(RunSfm(11, 40), RunSfm(11, 40)); }

TEST(SparseSfm, DifferentSeedStillAccurate) {
  const RunLog log = RunSfm(12345, 40);
  int ok = 0;
  for (const FrameResult& r : log.frames) ok += r.state == TrackingState::kOk;
  EXPECT_GE(ok, 28);
}

TEST(SparseSfm, TwoInstancesInterleavedEqualAlone) {
  const PinholeCamera K = testing::IntrinsicsOf(testing::Pinhole());
  constexpr int kInterleaved = 50;
  SparseSfm a(SfmOptions(), K, 7), b(SfmOptions(), K, 99);
  RunLog la, lb;
  for (int i = 0; i < kInterleaved; ++i) {
    Record(&la, a.Process(Images()[i], i * 33333333LL, i));
    // b sees the flight backwards for a while: a different stream in the same process.
    const int j = kFrames - 1 - i;
    Record(&lb, b.Process(Images()[j], i * 33333333LL, i));
  }
  for (KeyframeSnapshot& k : a.Finish()) la.all.push_back(k);
  ExpectIdentical(RunSfm(7, kInterleaved), la);
}

TEST(SparseSfm, RejectsBadInput) {
  const PinholeCamera K = testing::IntrinsicsOf(testing::Pinhole());
  SparseSfm sfm(SfmOptions(), K, 1);
  EXPECT_THROW(sfm.Process(cv::Mat(), 0, 0), std::invalid_argument);
  EXPECT_THROW(sfm.Process(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), 0, 0), std::invalid_argument);
  EXPECT_THROW(sfm.Process(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), 0, 0), std::invalid_argument);
  SfmOptions bad;
  bad.bundle.window_keyframes = 1;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("window_keyframes"), std::string::npos) << error;
  EXPECT_THROW(SparseSfm(bad, K, 1), std::invalid_argument);
  PinholeCamera badK = K;
  badK.fx = 0;
  EXPECT_THROW(SparseSfm(SfmOptions(), badK, 1), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::depth_sfm
