// Robustness of SparseSfm: blank and low-texture frames, pure rotation, fast motion and a teleport.
// Expectations: no crash, an honest tracking state (never "ok" with a wrong pose; "lost" or
// "initializing" when there is nothing to track), and recovery by re-initialisation.
#include <gtest/gtest.h>

#include <map>

#include "synthetic_flight.h"
#include "trailscope/depth_sfm/sparse_sfm.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_sfm {
namespace {

const std::vector<Eigen::Isometry3d>& FlightPoses() {
  static const auto p = testing::CorridorFlight(150);
  return p;
}
const std::vector<cv::Mat>& FlightImages() {
  static const auto f = testing::RenderFlightGrey(FlightPoses());
  return f;
}

struct Frame {
  cv::Mat grey;
  Eigen::Isometry3d T_world_cam;
  bool textured = true;
};

struct RunLog {
  std::vector<FrameResult> results;
  std::vector<KeyframeSnapshot> keyframes;
};

RunLog RunSfm(const std::vector<Frame>& frames, uint64_t seed = 3) {
  SparseSfm sfm(SfmOptions(), testing::IntrinsicsOf(testing::Pinhole()), seed);
  RunLog r;
  for (size_t i = 0; i < frames.size(); ++i) {
    FrameResult f =
        sfm.Process(frames[i].grey, static_cast<int64_t>(i) * 33333333, static_cast<int>(i));
    for (const KeyframeSnapshot& k : f.keyframes) r.keyframes.push_back(k);
    r.results.push_back(std::move(f));
  }
  for (KeyframeSnapshot& k : sfm.Finish()) r.keyframes.push_back(k);
  return r;
}

// Honesty: within each map, the frames claiming "ok" align to the truth by one Sim(3) with every
// frame's error below `tol` of that map's ground-truth path extent (max distance between ok
// frames).
void ExpectOkFramesAreRight(const RunLog& r, const std::vector<Frame>& frames, double tol) {
  std::map<int, std::vector<int>> by_map;
  for (const FrameResult& f : r.results)
    if (f.state == TrackingState::kOk) {
      ASSERT_TRUE(f.pose_valid);
      by_map[f.map_id].push_back(f.seq);
    } else {
      EXPECT_FALSE(f.pose_valid);
    }
  for (const auto& [map, seqs] : by_map) {
    std::vector<Eigen::Vector3d> est, gt;
    for (int s : seqs) {
      est.push_back(r.results[s].T_world_cam.t);
      gt.push_back(frames[s].T_world_cam.translation());
    }
    double extent = 0;
    for (const auto& a : gt)
      for (const auto& b : gt) extent = std::max(extent, (a - b).norm());
    if (seqs.size() < 5 || extent < 0.05) continue;  // too short to align meaningfully
    const eval::AteResult a = eval::AteOfPositions(est, gt);
    ASSERT_TRUE(a.valid);
    for (size_t i = 0; i < seqs.size(); ++i)
      EXPECT_LT((a.alignment.Apply(est[i]) - gt[i]).norm(), tol * extent)
          << "map " << map << " frame " << seqs[i] << " claims ok with a wrong pose";
  }
}

std::vector<Frame> FlightSegment(int from, int to, int step = 1) {
  std::vector<Frame> out;
  for (int i = from; i < to; i += step) out.push_back({FlightImages()[i], FlightPoses()[i]});
  return out;
}

TEST(SparseSfmRobustness, BlankFramesAreLostThenRecovered) {
  std::vector<Frame> frames = FlightSegment(0, 40);
  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
  for (int i = 0; i < 8; ++i) frames.push_back({blank, FlightPoses()[40 + i], false});
  for (const Frame& f : FlightSegment(48, 100)) frames.push_back(f);
  const RunLog r = RunSfm(frames);
  for (int i = 40; i < 48; ++i) {
    EXPECT_NE(r.results[i].state, TrackingState::kOk) << "blank frame " << i << " claims ok";
    EXPECT_FALSE(r.results[i].is_new_keyframe);
  }
  EXPECT_EQ(r.results[40].state, TrackingState::kLost) << r.results[40].reason;
  int recovered_at = -1;
  for (int i = 48; i < static_cast<int>(r.results.size()); ++i)
    if (r.results[i].state == TrackingState::kOk) {
      recovered_at = i;
      break;
    }
  ASSERT_GE(recovered_at, 0) << "never re-initialised after the blank frames";
  EXPECT_LE(recovered_at - 48, 25);
  EXPECT_GT(r.results[recovered_at].map_id, r.results[39].map_id);
  int ok_after = 0;
  for (int i = recovered_at; i < static_cast<int>(r.results.size()); ++i)
    ok_after += r.results[i].state == TrackingState::kOk;
  EXPECT_GE(ok_after, static_cast<int>(r.results.size()) - recovered_at - 2);
  ExpectOkFramesAreRight(r, frames, 0.05);
  // Every keyframe of the first map was closed with a final revision at the reset.
  std::map<int64_t, bool> final_of;
  for (const KeyframeSnapshot& k : r.keyframes) final_of[k.id] = final_of[k.id] || k.final;
  for (const auto& [id, f] : final_of) EXPECT_TRUE(f) << "keyframe " << id;
}

TEST(SparseSfmRobustness, LowTextureNeverClaimsTracking) {
  std::vector<Frame> frames = FlightSegment(0, 40);
  for (Frame& f : frames) {
    cv::Mat flat;
    f.grey.convertTo(flat, CV_8U, 0.02, 120);  // ~5 grey levels of texture left
    f.grey = flat;
  }
  const RunLog r = RunSfm(frames);
  for (const FrameResult& f : r.results) {
    EXPECT_EQ(f.state, TrackingState::kInitializing) << "frame " << f.seq << ": " << f.reason;
    EXPECT_FALSE(f.is_new_keyframe);
  }
  EXPECT_TRUE(r.keyframes.empty());
}

// Camera at the flight's frame-40 position rotating about its vertical axis.
std::vector<Frame> RotationFrames(int n, double deg_per_frame, const Eigen::Isometry3d& start) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d T = start;
    T.linear() =
        start.linear() * Eigen::AngleAxisd(i * deg_per_frame * M_PI / 180, Eigen::Vector3d::UnitY())
                             .toRotationMatrix();
    poses.push_back(T);
  }
  const std::vector<cv::Mat> imgs = testing::RenderFlightGrey(poses);
  std::vector<Frame> out;
  for (int i = 0; i < n; ++i) out.push_back({imgs[i], poses[i]});
  return out;
}

TEST(SparseSfmRobustness, PureRotationNeverInitialises) {
  const RunLog r = RunSfm(RotationFrames(50, 0.6, FlightPoses()[40]));
  for (const FrameResult& f : r.results) {
    EXPECT_EQ(f.state, TrackingState::kInitializing) << "frame " << f.seq << ": " << f.reason;
  }
  EXPECT_TRUE(r.keyframes.empty());
}

TEST(SparseSfmRobustness, RotationAfterInitialisationIsTrackedHonestly) {
  std::vector<Frame> frames = FlightSegment(0, 41);
  for (const Frame& f : RotationFrames(60, 0.75, FlightPoses()[40])) frames.push_back(f);
  const RunLog r = RunSfm(frames);
  // While the map is in view the rotation is tracked; every ok frame's rotation relative to the
  // last pre-rotation frame matches the truth.
  ASSERT_EQ(r.results[40].state, TrackingState::kOk);
  const Eigen::Quaterniond q40 = r.results[40].T_world_cam.q;
  int ok = 0;
  for (size_t i = 41; i < frames.size(); ++i) {
    const FrameResult& f = r.results[i];
    if (f.state != TrackingState::kOk || f.map_id != r.results[40].map_id) continue;
    ++ok;
    const Eigen::Quaterniond rel_est = q40.conjugate() * f.T_world_cam.q;
    const Eigen::Quaterniond rel_gt(frames[40].T_world_cam.linear().transpose() *
                                    frames[i].T_world_cam.linear());
    EXPECT_LT(rel_est.angularDistance(rel_gt) * 180 / M_PI, 0.5) << "frame " << i;
  }
  EXPECT_GE(ok, 20) << "rotation should be tracked while the map is in view";
  ExpectOkFramesAreRight(r, frames, 0.05);
}

TEST(SparseSfmRobustness, FastMotionIsHonest) {
  const std::vector<Frame> frames = FlightSegment(0, 150, 5);  // 5x the speed: ~12 cm a frame
  const RunLog r = RunSfm(frames);
  ExpectOkFramesAreRight(r, frames, 0.05);
  int ok = 0;
  for (const FrameResult& f : r.results) ok += f.state == TrackingState::kOk;
  std::printf("[ fast motion ] %d/%zu frames ok, %d maps\n", ok, frames.size(),
              r.results.back().map_id + 1);
}

// The first frame at or after `from` that claims ok, or -1.
int FirstOkFrom(const RunLog& r, int from) {
  for (int i = from; i < static_cast<int>(r.results.size()); ++i)
    if (r.results[i].state == TrackingState::kOk) return i;
  return -1;
}

// A burst of jumps far beyond what KLT can follow (35 frames of the flight, ~85 cm, per frame),
// then normal motion again: the burst must not be claimed as well tracked, and tracking must come
// back (same map or a new one) once the motion is trackable.
TEST(SparseSfmRobustness, FastMotionBurstIsLostThenRecovered) {
  std::vector<Frame> frames = FlightSegment(0, 40);
  for (const Frame& f : FlightSegment(40, 110, 35)) frames.push_back(f);  // 40, 75
  const int resume = static_cast<int>(frames.size());
  for (const Frame& f : FlightSegment(110, 150)) frames.push_back(f);
  const RunLog r = RunSfm(frames);
  ASSERT_EQ(r.results[40].state, TrackingState::kOk);
  ExpectOkFramesAreRight(r, frames, 0.05);
  const int recovered_at = FirstOkFrom(r, resume);
  ASSERT_GE(recovered_at, 0) << "never tracked again after the burst";
  EXPECT_LE(recovered_at - resume, 25);
  EXPECT_NE(r.results[41].state, TrackingState::kOk) << "the 85 cm jump claims ok";
  std::printf("[ burst ] jump frame %s, ok again %d frames after the burst, %d maps\n",
              ToString(r.results[41].state), recovered_at - resume, r.results.back().map_id + 1);
  int ok_after = 0;
  for (int i = recovered_at; i < static_cast<int>(r.results.size()); ++i)
    ok_after += r.results[i].state == TrackingState::kOk;
  EXPECT_GE(ok_after, static_cast<int>(r.results.size()) - recovered_at - 2);
}

TEST(SparseSfmRobustness, TeleportIsNotTrackedAsOk) {
  std::vector<Frame> frames = FlightSegment(0, 50);
  for (const Frame& f : FlightSegment(120, 150)) frames.push_back(f);  // jump 70 frames ahead
  const RunLog r = RunSfm(frames);
  ASSERT_EQ(r.results[49].state, TrackingState::kOk);
  EXPECT_NE(r.results[50].state, TrackingState::kOk) << r.results[50].reason;
  ExpectOkFramesAreRight(r, frames, 0.05);
  // ...and after the jump it re-initialises on the new view.
  const int recovered_at = FirstOkFrom(r, 50);
  ASSERT_GE(recovered_at, 0) << "never re-initialised after the teleport";
  EXPECT_LE(recovered_at - 50, 25);
  EXPECT_GT(r.results[recovered_at].map_id, r.results[49].map_id);
}

}  // namespace
}  // namespace trailscope::depth_sfm
