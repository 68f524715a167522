// Feature front-end choice for depth_sfm: FAST + pyramidal KLT tracking (what SparseSfm uses) vs
// ORB detection + descriptor matching, on consecutive frames of the synthetic corridor flight.
// Time per frame pair and, as counters, correspondence accuracy against the exact ground truth
// (each feature's rendered depth re-projected into the second frame):
//   tracks  - correspondences returned
//   med_err - median end-point error (px)
//   good    - fraction with error < 1 px
// Run: taskset -c 0 build/plugins/depth_sfm/benchmarks/sfm_feature_benchmark
#include <benchmark/benchmark.h>

#include <algorithm>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>

#include "synthetic_flight.h"
#include "trailscope/depth_sfm/feature_tracker.h"

namespace {

using trailscope::depth_sfm::FeatureOptions;
using trailscope::depth_sfm::FeatureTracker;
namespace st = trailscope::depth_sfm::testing;

struct Pair {
  st::FlightFrame a, b;
};

// Frames 40 and 40 + gap of the 150-frame flight (~2.4 cm and 0.2 deg per frame).
const Pair& PairAtGap(int gap) {
  static std::map<int, Pair> cache;
  auto it = cache.find(gap);
  if (it != cache.end()) return it->second;
  const auto poses = st::CorridorFlight(150);
  auto frames = st::RenderFlight({poses[40], poses[40 + gap]});
  return cache[gap] = Pair{frames[0], frames[1]};
}

// Ground-truth position in b of pixel p of a.
bool Truth(const Pair& P, const cv::Point2f& p, cv::Point2f* q) {
  const auto K = st::IntrinsicsOf(st::Pinhole());
  const float z = P.a.depth.at<float>(cvRound(p.y), cvRound(p.x));
  if (std::isnan(z)) return false;
  const Eigen::Vector3d Xa(z * (p.x - K.cx) / K.fx, z * (p.y - K.cy) / K.fy, z);
  const Eigen::Vector3d Xb = P.b.T_world_cam.inverse() * (P.a.T_world_cam * Xa);
  if (Xb.z() <= 0) return false;
  const Eigen::Vector2d uv = K.Project(Xb);
  *q = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  return true;
}

void Accuracy(benchmark::State& state, const Pair& P, const std::vector<cv::Point2f>& from,
              const std::vector<cv::Point2f>& to) {
  std::vector<double> err;
  for (size_t i = 0; i < from.size(); ++i) {
    cv::Point2f q;
    if (Truth(P, from[i], &q)) err.push_back(cv::norm(to[i] - q));
  }
  std::sort(err.begin(), err.end());
  state.counters["tracks"] = static_cast<double>(from.size());
  state.counters["med_err"] = err.empty() ? -1 : err[err.size() / 2];
  state.counters["good"] =
      err.empty()
          ? 0
          : static_cast<double>(std::lower_bound(err.begin(), err.end(), 1.0) - err.begin()) /
                err.size();
}

void BM_FastKlt(benchmark::State& state) {
  cv::setNumThreads(1);
  const Pair& P = PairAtGap(static_cast<int>(state.range(0)));
  FeatureOptions o;
  o.forward_backward_check = state.range(1) != 0;
  const FeatureTracker tracker(o);
  const std::vector<cv::Point2f> pts = tracker.Detect(P.a.grey, {});
  const auto pa = tracker.BuildPyramid(P.a.grey);
  std::vector<cv::Point2f> next;
  std::vector<unsigned char> ok;
  for (auto _ : state) {
    // Per frame: the new frame's pyramid, then tracking (detection happens only at keyframes).
    const auto pb = tracker.BuildPyramid(P.b.grey);
    tracker.Track(pa, pb, pts, {}, &next, &ok);
    benchmark::DoNotOptimize(next.data());
  }
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < pts.size(); ++i)
    if (ok[i]) from.push_back(pts[i]), to.push_back(next[i]);
  Accuracy(state, P, from, to);
}
BENCHMARK(BM_FastKlt)
    ->ArgsProduct({{1, 4}, {0, 1}})
    ->ArgNames({"gap", "fb"})
    ->Unit(benchmark::kMillisecond);

void BM_FastDetect(benchmark::State& state) {
  cv::setNumThreads(1);
  const Pair& P = PairAtGap(1);
  const FeatureTracker tracker{FeatureOptions()};
  std::vector<cv::Point2f> pts;
  for (auto _ : state) {
    pts = tracker.Detect(P.a.grey, {});
    benchmark::DoNotOptimize(pts.data());
  }
  state.counters["features"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_FastDetect)->Unit(benchmark::kMillisecond);

// ORB (OpenCV, 8 levels, 1000 features requested, like ORB-SLAM at 640x480) + brute-force Hamming
// matching with cross-check; per frame: detect + describe the new frame and match.
void BM_OrbMatch(benchmark::State& state) {
  cv::setNumThreads(1);
  const Pair& P = PairAtGap(static_cast<int>(state.range(0)));
  auto orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(P.a.grey, cv::noArray(), ka, da);
  cv::BFMatcher matcher(cv::NORM_HAMMING, /*crossCheck=*/true);
  std::vector<cv::DMatch> matches;
  for (auto _ : state) {
    orb->detectAndCompute(P.b.grey, cv::noArray(), kb, db);
    matcher.match(da, db, matches);
    benchmark::DoNotOptimize(matches.data());
  }
  std::vector<cv::Point2f> from, to;
  for (const cv::DMatch& m : matches)
    if (m.distance < 50) from.push_back(ka[m.queryIdx].pt), to.push_back(kb[m.trainIdx].pt);
  Accuracy(state, P, from, to);
}
BENCHMARK(BM_OrbMatch)->Arg(1)->Arg(4)->ArgName("gap")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
