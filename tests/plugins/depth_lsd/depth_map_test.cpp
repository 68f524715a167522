#include "trailscope/depth_lsd/depth_map.h"

#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core/utility.hpp>
#include <set>

#include "synthetic_sequence.h"

namespace trailscope::depth_lsd {
namespace {

using testing::MakeK;
using testing::Pose;
using testing::ToIntrinsics;

double Coverage(const DepthMap& d) {
  int n = 0;
  for (int idx : d.candidates()) n += d.hypotheses()[idx].valid ? 1 : 0;
  return d.candidates().empty() ? 0.0 : static_cast<double>(n) / d.candidates().size();
}

// The small keyframes of the hand-built tests below: 64x48, f = 50, centred principal point.
constexpr int kSmallW = 64, kSmallH = 48;
PinholeCamera SmallK() { return PinholeCamera{50, 50, 31.5, 23.5, kSmallW, kSmallH}; }

// Flat grey (128, gradient 0) with seeded uniform noise from column `first_textured` to the right
// edge.
cv::Mat GreyWithNoiseFrom(int first_textured, uint64_t seed) {
  cv::Mat img(kSmallH, kSmallW, CV_8U, cv::Scalar(128));
  cv::Mat textured = img(cv::Rect(first_textured, 0, kSmallW - first_textured, kSmallH));
  cv::RNG rng(seed);
  rng.fill(textured, cv::RNG::UNIFORM, 0, 255);
  return img;
}

// A vertical step edge, 0 left of x = 32 and 100 from it: |g| = 50 at x = 31, 32, 0 elsewhere.
cv::Mat StepEdge() {
  cv::Mat img(kSmallH, kSmallW, CV_8U, cv::Scalar(0));
  img(cv::Rect(32, 0, 32, kSmallH)).setTo(100);
  return img;
}

TEST(DepthMapTest, StereoOnExactViewsConvergesToTrueInverseDepth) {
  const auto scene = ts::make_corridor_scene(21);
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto T0 = Pose({0, 0, 0}, 0);
  const auto v0 = ts::render_rects(scene, k, T0);
  const ImagePyramid p0 = BuildPyramid(v0.grey, K);
  const cv::Mat gt = testing::InverseDepth(v0.depth);
  DepthMap dm(K, o);
  dm.SetKeyframeImage(p0);
  ASSERT_GT(dm.candidates().size(), 1000u);
  double first_err = 0;
  for (int i = 1; i <= 5; ++i) {
    const auto Ti = Pose({0.04 * i, -0.01 * i, 0.03 * i}, 0.004 * i);
    const auto vi = ts::render_rects(scene, k, Ti);
    const StereoStats st = dm.Update(p0, BuildPyramid(vi.grey, K), testing::Relative(Ti, T0));
    EXPECT_FALSE(st.skipped_baseline);
    dm.Regularize();
    int n = 0;
    const double err = testing::MedianRelativeError(dm.IdepthImage(false), gt, 1.0, &n);
    if (i == 1) {
      first_err = err;
      EXPECT_GT(st.created, 1000);
    }
    std::printf(
        "update %d: created %d fused %d inconsistent %d failed %d geometry %d, "
        "median rel err %.4f on %d px, coverage of candidates %.3f\n",
        i, st.created, st.fused, st.inconsistent, st.failed_match, st.skipped_geometry, err, n,
        Coverage(dm));
  }
  int n = 0;
  const double err = testing::MedianRelativeError(dm.IdepthImage(false), gt, 1.0, &n);
  EXPECT_LT(err, 0.10);
  EXPECT_LE(err, first_err + 0.01);
  EXPECT_GT(Coverage(dm), 0.3);
  // Smoothed values are as good.
  EXPECT_LT(testing::MedianRelativeError(dm.IdepthImage(true), gt, 1.0), 0.10);
}

// --threads: the stereo batches run in parallel; every count gives the same hypotheses and counts.
TEST(DepthMapTest, OneAndTwoLibraryThreadsGiveTheSameUpdate) {
  const auto scene = ts::make_corridor_scene(21);
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto T0 = Pose({0, 0, 0}, 0);
  const ImagePyramid p0 = BuildPyramid(ts::render_rects(scene, k, T0).grey, K);
  std::vector<ImagePyramid> views;
  std::vector<SE3> poses;
  for (int i = 1; i <= 3; ++i) {
    const auto Ti = Pose({0.04 * i, -0.01 * i, 0.03 * i}, 0.004 * i);
    views.push_back(BuildPyramid(ts::render_rects(scene, k, Ti).grey, K));
    poses.push_back(testing::Relative(Ti, T0));
  }
  const int before = cv::getNumThreads();
  auto run = [&](int threads, std::vector<StereoStats>* stats) {
    cv::setNumThreads(threads);
    DepthMap dm(K, o);
    dm.SetKeyframeImage(p0);
    for (size_t i = 0; i < views.size(); ++i) stats->push_back(dm.Update(p0, views[i], poses[i]));
    return dm;
  };
  std::vector<StereoStats> sa, sb;
  const DepthMap a = run(1, &sa), b = run(2, &sb);
  cv::setNumThreads(before);
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].created, sb[i].created) << i;
    EXPECT_EQ(sa[i].fused, sb[i].fused) << i;
    EXPECT_EQ(sa[i].inconsistent, sb[i].inconsistent) << i;
    EXPECT_EQ(sa[i].failed_match, sb[i].failed_match) << i;
    EXPECT_EQ(sa[i].skipped_geometry, sb[i].skipped_geometry) << i;
    EXPECT_EQ(sa[i].dropped, sb[i].dropped) << i;
  }
  EXPECT_GT(sa[0].created, 1000);
  ASSERT_EQ(a.hypotheses().size(), b.hypotheses().size());
  const cv::Mat ia = a.IdepthImage(false), ib = b.IdepthImage(false);
  const cv::Mat va = a.VarianceImage(false), vb = b.VarianceImage(false);
  EXPECT_EQ(std::memcmp(ia.data, ib.data, ia.total() * ia.elemSize()), 0);
  EXPECT_EQ(std::memcmp(va.data, vb.data, va.total() * va.elemSize()), 0);
}

TEST(DepthMapTest, TinyBaselineSkipsTheUpdate) {
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto v0 = ts::render_rects(ts::make_corridor_scene(21), k, Pose({0, 0, 0}, 0));
  const ImagePyramid p0 = BuildPyramid(v0.grey, K);
  DepthMap dm(K, o);
  dm.SetKeyframeImage(p0);
  const StereoStats st = dm.Update(p0, p0, SE3::Exp((Vec6() << 0, 0, 0, 0.01, 0, 0).finished()));
  EXPECT_TRUE(st.skipped_baseline);
  EXPECT_EQ(dm.CountValid(), 0);
}

TEST(DepthMapTest, PropagationCarriesExactDepthToTheNextView) {
  const auto scene = ts::make_corridor_scene(22);
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto T0 = Pose({0, 0, 0}, 0), T1 = Pose({0.1, 0, 0.3}, 0.05);
  const auto v0 = ts::render_rects(scene, k, T0), v1 = ts::render_rects(scene, k, T1);
  const ImagePyramid p0 = BuildPyramid(v0.grey, K), p1 = BuildPyramid(v1.grey, K);
  const cv::Mat gt0 = testing::InverseDepth(v0.depth), gt1 = testing::InverseDepth(v1.depth);
  cv::Mat var(gt0.size(), CV_32F, cv::Scalar(1e-4f));
  const DepthMap d0 = DepthMap::FromImages(K, o, gt0, var);
  PropagationStats ps;
  DepthMap d1 = DepthMap::Propagate(d0, p0.image[0], p1, testing::Relative(T1, T0), &ps);
  EXPECT_GT(ps.carried, 20000);
  int n = 0;
  // Nearest-pixel splatting: a pixel's depth may belong to its neighbour (≤ 1 px of parallax).
  EXPECT_LT(testing::MedianRelativeError(d1.IdepthImage(false), gt1, 1.0, &n), 0.02);
  EXPECT_GT(n, 20000);
  // Variances scale with (d_new/d_old)^4: a point that came nearer has a larger variance.
  const int filled = d1.FillHoles(p1);
  EXPECT_GE(filled, 0);
  d1.Regularize();
  EXPECT_LT(testing::MedianRelativeError(d1.IdepthImage(true), gt1, 1.0), 0.02);
}

TEST(DepthMapTest, ScaleIdepthNormalisesTheMean) {
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto v0 = ts::render_rects(ts::make_corridor_scene(23), k, Pose({0, 0, 0}, 0));
  const cv::Mat gt = testing::InverseDepth(v0.depth);
  DepthMap d = DepthMap::FromImages(K, o, gt, cv::Mat(gt.size(), CV_32F, cv::Scalar(1e-3f)));
  const double mean = d.MeanIdepth();
  ASSERT_GT(mean, 0);
  d.ScaleIdepth(1.0 / mean);
  EXPECT_NEAR(d.MeanIdepth(), 1.0, 1e-5);
}

TEST(DepthMapTest, RandomInitIsDeterministicGivenTheSeed) {
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto v0 = ts::render_rects(ts::make_corridor_scene(23), k, Pose({0, 0, 0}, 0));
  const ImagePyramid p0 = BuildPyramid(v0.grey, K);
  DepthMap a(K, o), b(K, o), c(K, o);
  for (DepthMap* d : {&a, &b, &c}) d->SetKeyframeImage(p0);
  std::mt19937_64 r1(5), r2(5), r3(6);
  a.InitializeRandom(&r1), b.InitializeRandom(&r2), c.InitializeRandom(&r3);
  EXPECT_EQ(cv::norm(a.IdepthImage(), b.IdepthImage(), cv::NORM_INF), 0.0);
  EXPECT_GT(
      cv::norm(a.IdepthImage() - c.IdepthImage(), cv::NORM_L1, a.IdepthImage() == a.IdepthImage()),
      0.0);
}

}  // namespace
}  // namespace trailscope::depth_lsd

namespace trailscope::depth_lsd {
namespace {

// Regression: depths carried onto pixels too flat for stereo were never observed again and piled
// up over keyframes (stale, uncorrectable). Propagation drops them; 0 keeps the old behaviour.
TEST(DepthMapTest, PropagationDropsDepthsLandingOnFlatPixels) {
  const int W = kSmallW, H = kSmallH;
  const PinholeCamera K = SmallK();
  const ImagePyramid pyr = BuildPyramid(GreyWithNoiseFrom(W / 2, 3), K);
  for (double min_grad : {5.0, 0.0}) {
    LsdOptions o;
    o.keyframe.propagation_min_grad = min_grad;
    cv::Mat id(H, W, CV_32F, cv::Scalar(1.f)), var(H, W, CV_32F, cv::Scalar(0.01f));
    const DepthMap old_map = DepthMap::FromImages(K, o, id, var);
    PropagationStats st;
    const DepthMap m = DepthMap::Propagate(old_map, pyr.image[0], pyr, SE3(), &st);
    int left_valid = 0, right_valid = 0;
    for (int y = 2; y < H - 2; ++y)
      for (int x = 2; x < W - 2; ++x) {
        if (x > W / 2 - 3 && x < W / 2 + 3) continue;  // the edge between the halves has gradient
        (x < W / 2 ? left_valid : right_valid) += m.hypotheses()[y * W + x].valid;
      }
    if (min_grad > 0) {
      EXPECT_EQ(left_valid, 0);
      EXPECT_GT(st.flat, 0);
    } else {
      EXPECT_GT(left_valid, 500);
      EXPECT_EQ(st.flat, 0);
    }
    EXPECT_GT(right_valid, 500);
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd

namespace trailscope::depth_lsd {
namespace {

// The sparse regularisation pass (used below regularization.sparse_below_fraction) must give
// exactly the dense pass's result.
TEST(DepthMapTest, SparseAndDenseRegularisationAgreeExactly) {
  const int W = 96, H = 64;
  PinholeCamera K{80, 80, 47.5, 31.5, W, H};
  for (double density : {0.05, 0.3, 0.9}) {
    cv::Mat id(H, W, CV_32F, cv::Scalar(NAN)), var(H, W, CV_32F, cv::Scalar(NAN));
    cv::RNG rng(11);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (rng.uniform(0.0, 1.0) < density) {
          id.at<float>(y, x) =
              static_cast<float>(0.5 + 0.01 * x + rng.gaussian(0.05) + (x > 60 ? 1.0 : 0.0));
          var.at<float>(y, x) = static_cast<float>(rng.uniform(0.0005, 0.02));
        }
    LsdOptions dense_o, sparse_o;
    dense_o.regularization.sparse_below_fraction = 0.0;
    sparse_o.regularization.sparse_below_fraction = 1.01;
    DepthMap dense = DepthMap::FromImages(K, dense_o, id, var),
             sparse = DepthMap::FromImages(K, sparse_o, id, var);
    const int nd = dense.Regularize(), ns = sparse.Regularize();
    EXPECT_EQ(nd, ns);
    EXPECT_GT(nd, 0);
    int differ = 0;
    for (size_t i = 0; i < dense.hypotheses().size(); ++i) {
      const DepthHypothesis &a = dense.hypotheses()[i], &b = sparse.hypotheses()[i];
      if (a.valid != b.valid ||
          (a.valid && (a.idepth_smoothed != b.idepth_smoothed || a.var_smoothed != b.var_smoothed)))
        ++differ;
    }
    EXPECT_EQ(differ, 0) << "density " << density;
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd

namespace trailscope::depth_lsd {
namespace {

// Candidate pixels: own gradient (radius 0) or LSD-SLAM's 3x3 maximum (radius 1, the default).
TEST(DepthMapTest, CandidateGradientRadiusSelectsTheEdgeNeighbourhood) {
  const int W = kSmallW;
  const PinholeCamera K = SmallK();
  const ImagePyramid pyr = BuildPyramid(StepEdge(), K);
  for (int r : {0, 1}) {
    LsdOptions o;
    o.stereo.candidate_grad_radius = r;
    DepthMap d(K, o);
    d.SetKeyframeImage(pyr);
    std::set<int> cols;
    for (int idx : d.candidates()) cols.insert(idx % W);
    if (r == 0)
      EXPECT_EQ(cols, (std::set<int>{31, 32}));
    else
      EXPECT_EQ(cols, (std::set<int>{30, 31, 32, 33}));
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd

namespace trailscope::depth_lsd {
namespace {

// Hole filling (LSD-SLAM): an empty pixel whose window maximum gradient reaches hole_fill_min_grad
// and whose 5x5 window's validity counters sum to more than hole_fill_min_validity_sum (30; the
// hypotheses here have validity 5) gets their inverse-variance weighted mean, σ² = random_init_var
// and validity 0; decided on the map before the pass (no cascade), never on flat pixels, and a
// second pass does not grow the map through filled pixels (validity 0).
TEST(DepthMapTest, HoleFillingUsesTheWindowAndDoesNotCascade) {
  const int W = kSmallW, H = kSmallH;
  const PinholeCamera K = SmallK();
  const ImagePyramid pyr = BuildPyramid(GreyWithNoiseFrom(16, 5), K);
  LsdOptions o;
  cv::Mat id(H, W, CV_32F, cv::Scalar(NAN)), var(H, W, CV_32F, cv::Scalar(NAN));
  id(cv::Rect(20, 20, 10, 10)).setTo(0.5f),
      var(cv::Rect(20, 20, 10, 10)).setTo(0.01f);  // textured block
  id(cv::Rect(2, 20, 10, 10)).setTo(0.5f), var(cv::Rect(2, 20, 10, 10)).setTo(0.01f);  // flat block
  id.at<float>(25, 25) = NAN, id.at<float>(25, 7) = NAN;      // a hole in each
  id.at<float>(10, 50) = 2.f, var.at<float>(10, 50) = 0.01f;  // an isolated hypothesis
  DepthMap d = DepthMap::FromImages(K, o, id, var);
  d.SetKeyframeImage(pyr);
  const auto& h = d.hypotheses();
  auto at = [&](int x, int y) -> const DepthHypothesis& { return h[y * W + x]; };
  const int filled = d.FillHoles(pyr);
  EXPECT_GT(filled, 0);
  ASSERT_TRUE(at(25, 25).valid);
  EXPECT_EQ(at(25, 25).idepth, 0.5f);
  EXPECT_EQ(at(25, 25).var, static_cast<float>(o.filter.random_init_var));
  EXPECT_EQ(at(25, 25).validity, 0);
  EXPECT_TRUE(at(30, 25).valid);   // 10 neighbours in its window (columns 28, 29)
  EXPECT_FALSE(at(31, 25).valid);  // 5 before the pass; would be 10 if fills cascaded
  EXPECT_FALSE(at(25, 7).valid);   // flat: no gradient to fill on
  EXPECT_FALSE(at(51, 10).valid);  // one neighbour only
  // Again: (31, 25) now has the filled column 30 in its window, but those add validity 0.
  d.FillHoles(pyr);
  EXPECT_FALSE(at(31, 25).valid);
  // A confirmed neighbourhood (validity 20) fills from fewer hypotheses: 2 x 20 > 30.
  cv::Mat id3(H, W, CV_32F, cv::Scalar(NAN)), var3(H, W, CV_32F, cv::Scalar(NAN));
  id3.at<float>(30, 40) = id3.at<float>(30, 41) = 1.f,
                    var3.at<float>(30, 40) = var3.at<float>(30, 41) = 0.01f;
  DepthMap d3 = DepthMap::FromImages(K, o, id3, var3);
  d3.FillHoles(pyr);
  EXPECT_FALSE(d3.hypotheses()[30 * W + 42].valid);  // 2 x 5 = 10
  for (auto& hh : d3.mutable_hypotheses())
    if (hh.valid) hh.validity = 20;
  d3.FillHoles(pyr);
  EXPECT_TRUE(d3.hypotheses()[30 * W + 42].valid);  // 2 x 20 = 40
  // Weighted mean: a hole between idepth 1 (σ² 0.01) and idepth 2 (σ² 0.04) columns.
  cv::Mat id2(H, W, CV_32F, cv::Scalar(NAN)), var2(H, W, CV_32F, cv::Scalar(NAN));
  id2(cv::Rect(38, 20, 2, 5)).setTo(1.f), var2(cv::Rect(38, 20, 2, 5)).setTo(0.01f);
  id2(cv::Rect(41, 20, 2, 5)).setTo(2.f), var2(cv::Rect(41, 20, 2, 5)).setTo(0.04f);
  DepthMap d2 = DepthMap::FromImages(K, o, id2, var2);
  d2.FillHoles(pyr);
  ASSERT_TRUE(d2.hypotheses()[22 * W + 40].valid);
  EXPECT_NEAR(d2.hypotheses()[22 * W + 40].idepth, (100.0 * 1 + 25.0 * 2) / 125.0, 1e-6);
}

// Propagation keeps a depth that lands next to an edge (window maximum gradient ≥ 5) even when the
// pixel's own central-difference gradient is 0, as LSD-SLAM tests its max-gradient image.
TEST(DepthMapTest, PropagationTestsTheWindowMaximumGradient) {
  const int W = kSmallW, H = kSmallH;
  const PinholeCamera K = SmallK();
  const ImagePyramid pyr = BuildPyramid(StepEdge(), K);
  LsdOptions o;
  cv::Mat id(H, W, CV_32F, cv::Scalar(1.f)), var(H, W, CV_32F, cv::Scalar(0.01f));
  const DepthMap old_map = DepthMap::FromImages(K, o, id, var);
  PropagationStats st;
  const DepthMap m = DepthMap::Propagate(old_map, pyr.image[0], pyr, SE3(), &st);
  for (int y = 2; y < H - 2; ++y) {
    EXPECT_FALSE(m.hypotheses()[y * W + 29].valid);
    EXPECT_TRUE(m.hypotheses()[y * W + 30].valid);
    EXPECT_TRUE(m.hypotheses()[y * W + 33].valid);
    EXPECT_FALSE(m.hypotheses()[y * W + 34].valid);
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd

namespace trailscope::depth_lsd {
namespace {

// A hole-filled depth stereo never confirmed (validity 0) is not carried to the next keyframe
// (propagation_min_validity 1); with 0 every hypothesis is.
TEST(DepthMapTest, PropagationDropsNeverConfirmedFills) {
  const int W = kSmallW, H = kSmallH;
  const PinholeCamera K = SmallK();
  const ImagePyramid pyr = BuildPyramid(GreyWithNoiseFrom(0, 9), K);
  for (int min_validity : {1, 0}) {
    LsdOptions o;
    o.keyframe.propagation_min_validity = min_validity;
    cv::Mat id(H, W, CV_32F, cv::Scalar(1.f)), var(H, W, CV_32F, cv::Scalar(0.01f));
    DepthMap old_map = DepthMap::FromImages(K, o, id, var);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W / 2; ++x)
        old_map.mutable_hypotheses()[y * W + x].validity = 0;  // "filled"
    PropagationStats st;
    const DepthMap m = DepthMap::Propagate(old_map, pyr.image[0], pyr, SE3(), &st);
    int left = 0, right = 0;
    for (int y = 2; y < H - 2; ++y)
      for (int x = 2; x < W - 2; ++x) (x < W / 2 ? left : right) += m.hypotheses()[y * W + x].valid;
    EXPECT_GT(right, 800);
    if (min_validity > 0) {
      EXPECT_EQ(left, 0);
      EXPECT_EQ(st.unconfirmed, H * W / 2);
    } else {
      EXPECT_GT(left, 800);
      EXPECT_EQ(st.unconfirmed, 0);
    }
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd
