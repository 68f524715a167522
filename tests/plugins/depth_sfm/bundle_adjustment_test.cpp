#include "trailscope/depth_sfm/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <random>

namespace trailscope::depth_sfm {
namespace {

// The 640x480 test camera: fx = fy = 500, the principal point at the image centre.
const PinholeCamera kCamera{500, 500, 319.5, 239.5, 640, 480};

// Five cameras moving sideways past 200 points 3..7 m away; the truth and a perturbed copy.
struct Truth {
  BaProblem truth, noisy;
};

Truth MakeProblem(double pixel_noise, uint32_t seed) {
  const PinholeCamera K = kCamera;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  Truth t;
  for (int c = 0; c < 5; ++c) {
    BaCamera cam;
    cam.q_cam_world = Eigen::Quaterniond(Eigen::AngleAxisd(0.03 * c, Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d centre(0.25 * c, 0.02 * c, 0.1 * c);
    cam.t_cam_world = -(cam.q_cam_world * centre);
    cam.fixed = c < 2;  // two fixed cameras fix the gauge (incl. scale)
    t.truth.cameras.push_back(cam);
  }
  for (int p = 0; p < 200; ++p) {
    const double z = 3 + 4 * u(rng);
    t.truth.points.push_back({Eigen::Vector3d((u(rng) - 0.3) * z, (u(rng) - 0.5) * 0.8 * z, z)});
  }
  for (int p = 0; p < 200; ++p)
    for (int c = 0; c < 5; ++c) {
      const BaCamera& cam = t.truth.cameras[c];
      const Eigen::Vector3d Xc = cam.q_cam_world * t.truth.points[p].X_world + cam.t_cam_world;
      const Eigen::Vector2d px = K.Project(Xc);
      if (px.x() < 0 || px.y() < 0 || px.x() >= K.width || px.y() >= K.height) continue;
      t.truth.observations.push_back({c, p, px + pixel_noise * Eigen::Vector2d(g(rng), g(rng))});
    }
  t.noisy = t.truth;
  for (size_t c = 2; c < t.noisy.cameras.size(); ++c) {
    BaCamera& cam = t.noisy.cameras[c];
    cam.q_cam_world = Eigen::Quaterniond(Eigen::AngleAxisd(
                          0.01, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())) *
                      cam.q_cam_world;
    cam.t_cam_world += 0.03 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  for (BaPoint& p : t.noisy.points) p.X_world += 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  return t;
}

double CentreError(const BaCamera& a, const BaCamera& b) {
  return ((a.q_cam_world.conjugate() * a.t_cam_world) - (b.q_cam_world.conjugate() * b.t_cam_world))
      .norm();
}

TEST(BundleAdjustment, ReducesReprojectionErrorAndRecoversPosesAndPoints) {
  Truth t = MakeProblem(0.2, 1);
  BundleOptions o;
  o.max_iterations = 50;
  BaProblem p = t.noisy;
  const BundleSummary s = BundleAdjust(&p, kCamera, o);
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_GT(s.initial_rmse_px, 5.0);
  EXPECT_LT(s.final_rmse_px, 0.3);  // ~ the 0.2 px noise per axis (x sqrt(2) for the 2-vector)
  for (size_t c = 2; c < p.cameras.size(); ++c) {
    EXPECT_LT(CentreError(p.cameras[c], t.truth.cameras[c]), 0.005) << "camera " << c;
    EXPECT_LT(p.cameras[c].q_cam_world.angularDistance(t.truth.cameras[c].q_cam_world), 1e-3);
  }
  double before = 0, after = 0;
  for (size_t i = 0; i < p.points.size(); ++i) {
    before += (t.noisy.points[i].X_world - t.truth.points[i].X_world).norm();
    after += (p.points[i].X_world - t.truth.points[i].X_world).norm();
  }
  EXPECT_LT(after, 0.25 * before);
  for (int c = 0; c < 2; ++c) {  // fixed cameras stay put
    EXPECT_EQ(p.cameras[c].t_cam_world, t.noisy.cameras[c].t_cam_world);
  }
}

TEST(BundleAdjustment, RobustLossKeepsOutliersVisible) {
  Truth t = MakeProblem(0.3, 2);
  BaProblem p = t.noisy;
  for (size_t i = 0; i < p.observations.size(); i += 37)
    p.observations[i].pixel += Eigen::Vector2d(25, -15);
  BundleOptions o;
  o.max_iterations = 50;
  const BundleSummary s = BundleAdjust(&p, kCamera, o);
  ASSERT_TRUE(s.ok);
  int flagged = 0, total = 0;
  for (size_t i = 0; i < p.observations.size(); i += 37) {
    ++total;
    flagged += s.residual_px[i] > o.outlier_threshold_px;
  }
  EXPECT_EQ(flagged, total);  // the Huber loss does not let them drag the solution onto them
  for (size_t c = 2; c < p.cameras.size(); ++c)
    EXPECT_LT(CentreError(p.cameras[c], t.truth.cameras[c]), 0.01);
}

TEST(BundleAdjustment, PointCovarianceShrinksWithMoreViews) {
  Truth t = MakeProblem(0.0, 3);
  BaProblem few = t.truth, many = t.truth;
  // Point 0 in "few" keeps only its first two observations.
  int kept = 0;
  std::vector<BaObservation> obs;
  for (const BaObservation& o : few.observations)
    if (o.point != 0 || kept++ < 2) obs.push_back(o);
  few.observations = obs;
  BundleOptions o;
  o.max_iterations = 0;  // covariance at the truth
  const BundleSummary sf = BundleAdjust(&few, kCamera, o);
  const BundleSummary sm = BundleAdjust(&many, kCamera, o);
  ASSERT_TRUE(sf.covariance_valid[0] && sm.covariance_valid[0]);
  EXPECT_GT(sf.point_covariance[0].trace(), sm.point_covariance[0].trace());
  const BaCamera& cam = t.truth.cameras[0];
  const double v = InverseDepthVariance(sm.point_covariance[0], cam.q_cam_world, cam.t_cam_world,
                                        t.truth.points[0].X_world);
  EXPECT_GT(v, 0);
  // Scales with the pixel noise squared.
  o.pixel_noise_px = 2.0;
  const BundleSummary s2 = BundleAdjust(&many, kCamera, o);
  EXPECT_NEAR(s2.point_covariance[0].trace(), 4 * sm.point_covariance[0].trace(),
              1e-9 * sm.point_covariance[0].trace() + 1e-15);
}

// With the cameras fixed, sigma^2 (J^T J)^-1 is the covariance of the least-squares point: compare
// it with the scatter of the estimates over many noise draws.
TEST(BundleAdjustment, PointCovarianceMatchesMonteCarlo) {
  const PinholeCamera K = kCamera;
  const Eigen::Vector3d X(0.4, -0.3, 5.0);
  BaProblem base;
  for (int c = 0; c < 3; ++c) {
    BaCamera cam;
    cam.t_cam_world = -Eigen::Vector3d(0.3 * c, 0.05 * c, 0.2 * c);
    cam.fixed = true;
    base.cameras.push_back(cam);
  }
  base.points.push_back({X});
  BundleOptions o;
  o.max_iterations = 20;
  o.function_tolerance = 1e-12;
  o.huber_delta_px = 100;  // no robust down-weighting: plain least squares
  o.pixel_noise_px = 0.7;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, o.pixel_noise_px);
  const int trials = 400;
  std::vector<Eigen::Vector3d> est;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int t = 0; t < trials; ++t) {
    BaProblem p = base;
    for (int c = 0; c < 3; ++c)
      p.observations.push_back(
          {c, 0, K.Project(p.cameras[c].t_cam_world + X) + Eigen::Vector2d(g(rng), g(rng))});
    const BundleSummary s = BundleAdjust(&p, K, o);
    ASSERT_TRUE(s.ok && s.covariance_valid[0]);
    est.push_back(p.points[0].X_world);
    predicted += s.point_covariance[0] / trials;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : est) mean += e / trials;
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  for (const auto& e : est) empirical += (e - mean) * (e - mean).transpose() / (trials - 1);
  // Depth variance dominates; 400 draws estimate it to ~7% (1 sigma).
  EXPECT_NEAR(empirical(2, 2) / predicted(2, 2), 1.0, 0.25);
  EXPECT_NEAR(empirical.trace() / predicted.trace(), 1.0, 0.25);
  const double v_pred =
      InverseDepthVariance(predicted, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), X);
  double v_emp = 0, m = 0;
  for (const auto& e : est) m += 1.0 / e.z() / trials;
  for (const auto& e : est) v_emp += (1.0 / e.z() - m) * (1.0 / e.z() - m) / (trials - 1);
  EXPECT_NEAR(v_emp / v_pred, 1.0, 0.25);
}

TEST(BundleAdjustment, RejectsBadIndices) {
  Truth t = MakeProblem(0.0, 4);
  t.noisy.observations.push_back({9, 0, {0, 0}});
  EXPECT_THROW(BundleAdjust(&t.noisy, kCamera, BundleOptions()), std::invalid_argument);
}

TEST(BundleAdjustment, InverseDepthVarianceFirstOrder) {
  // Camera at the origin, point on the axis at z = 2 with sigma_z = 0.1: var(1/z) = 0.01 / 16.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(2, 2) = 0.01;
  EXPECT_NEAR(InverseDepthVariance(cov, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(0, 0, 2)),
              0.01 / 16, 1e-15);
}

}  // namespace
}  // namespace trailscope::depth_sfm
