#include "trailscope/depth_lsd/two_view_init.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace trailscope::depth_lsd {

void TwoViewInitializer::SetFirstFrame(const cv::Mat& grey8) {
  first_ = grey8.clone();
  prev_ = first_;
  cv::goodFeaturesToTrack(first_, first_pts_, o_.max_corners, o_.corner_quality,
                          o_.corner_min_distance);
  prev_pts_ = first_pts_;
  first_count_ = first_pts_.size();
  waited_ = 0;
}

TwoViewResult TwoViewInitializer::AddFrame(const cv::Mat& grey8) {
  TwoViewResult r;
  ++waited_;
  if (waited_ > o_.max_wait_frames) {
    r.gave_up = true;
    r.reason = "no usable parallax within max_wait_frames";
    return r;
  }
  if (prev_pts_.size() < 8) {
    r.reason = "too few tracked corners";
    r.gave_up = true;
    return r;
  }
  std::vector<cv::Point2f> next;
  std::vector<uint8_t> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev_, grey8, prev_pts_, next, status, err);
  std::vector<cv::Point2f> f0, f1;
  std::vector<double> par;
  for (size_t i = 0; i < next.size(); ++i) {
    if (!status[i]) continue;
    f0.push_back(first_pts_[i]);
    f1.push_back(next[i]);
    par.push_back(cv::norm(next[i] - first_pts_[i]));
  }
  first_pts_ = f0, prev_pts_ = f1, prev_ = grey8.clone();
  // A rotating camera carries the corners out of view long before translation gives parallax: a
  // start on the few left would hold a map of a sliver of the image. Start again from this frame.
  if (f0.size() < 8 || f0.size() < o_.min_corner_fraction * first_count_) {
    r.reason = "too few tracked corners (" + std::to_string(f0.size()) + " of " +
               std::to_string(first_count_) + ")";
    r.gave_up = true;
    return r;
  }
  std::nth_element(par.begin(), par.begin() + par.size() / 2, par.end());
  r.median_parallax_px = par[par.size() / 2];
  if (r.median_parallax_px < o_.min_parallax_px) {
    r.reason = "waiting for parallax";
    return r;
  }
  const cv::Mat K = (cv::Mat_<double>(3, 3) << K_.fx, 0, K_.cx, 0, K_.fy, K_.cy, 0, 0, 1);
  // OpenCV's RANSAC draws from the thread's cv::theRNG(): seed it so the result depends only on
  // our seed and the input (the stream is reseeded on every call).
  cv::theRNG().state = seed_ ^ 0x9E3779B97F4A7C15ULL;
  cv::Mat inl;
  const cv::Mat E = cv::findEssentialMat(f0, f1, K, cv::RANSAC, o_.ransac_confidence,
                                         o_.ransac_threshold_px, inl);
  if (E.empty() || E.rows != 3) {
    r.reason = "essential matrix failed";
    return r;
  }
  cv::Mat R, t;
  const int e_good = cv::recoverPose(E, f0, f1, K, R, t, inl);
  // Candidate poses: the essential matrix's, and the decompositions of the homography. On a
  // dominant plane (trailsim's ground) the essential matrix is ill-conditioned and RANSAC often
  // returns the plane's twin solution (translation along the plane normal, ~90° off); the
  // homography decomposition contains both twins (Faugeras & Lustman 1988; ORB-SLAM's H/E model
  // selection, Mur-Artal et al. 2015, addresses the same ambiguity). Every candidate is scored on
  // all correspondences here; the caller decides between the well-supported ones photometrically.
  // A candidate from OpenCV's (R, t), translation normalised. Candidate 0 is the essential
  // matrix's (the caller relies on that order).
  std::vector<SE3> cands;
  auto add_candidate = [&cands](const cv::Mat& Rc, const cv::Mat& tc) {
    Eigen::Matrix3d Re;
    Eigen::Vector3d te;
    cv::cv2eigen(Rc, Re);
    cv::cv2eigen(tc, te);
    cands.emplace_back(Re, te.normalized());
  };
  add_candidate(R, t);  // recoverPose returns a unit translation
  cv::theRNG().state = seed_ ^ 0x51ED270B27E3A5C1ULL;
  cv::Mat h_inl;
  const cv::Mat H = cv::findHomography(f0, f1, cv::RANSAC, o_.ransac_threshold_px, h_inl);
  r.essential_inliers = cv::countNonZero(inl);
  r.homography_inliers = h_inl.empty() ? 0 : cv::countNonZero(h_inl);
  if (!H.empty()) {
    std::vector<cv::Mat> Rs, ts, ns;
    cv::decomposeHomographyMat(H, K, Rs, ts, ns);
    for (size_t i = 0; i < Rs.size(); ++i)
      if (cv::norm(ts[i]) >= 1e-9) add_candidate(Rs[i], ts[i]);  // pure rotation: no depth from it
  }
  std::vector<Eigen::Vector2d> n0(f0.size()), n1(f0.size());
  for (size_t i = 0; i < f0.size(); ++i) {
    n0[i] = Eigen::Vector2d((f0[i].x - K_.cx) / K_.fx, (f0[i].y - K_.cy) / K_.fy);
    n1[i] = Eigen::Vector2d((f1[i].x - K_.cx) / K_.fx, (f1[i].y - K_.cy) / K_.fy);
  }
  const double focal = std::sqrt(K_.fx * K_.fy);
  int best = -1;
  for (size_t c = 0; c < cands.size(); ++c) {
    const int sc = TwoViewSupport(cands[c], n0, n1, o_.ransac_threshold_px / focal);
    r.candidate_support.push_back(sc);
    if (best < 0 || sc > r.candidate_support[best]) best = static_cast<int>(c);
  }
  r.candidates = cands;
  r.inliers = r.candidate_support[best];
  r.T_frame_first = cands[best];
  // Parallax that depth can come from: what is left of the corners' motion after the best pure
  // rotation is taken out (see RotationFreeParallax). A rotating camera moves corners by hundreds
  // of pixels and gives none; initialising on it makes up the geometry (TUM fr1_rpy: 288 px of KLT
  // motion, mostly rotation, at frame 12). The essential matrix's own rotation cannot be used for
  // this: with little translation any translation direction fits and its rotation is poor.
  {
    r.translation_parallax_px = RotationFreeParallax(n0, n1, K_.fx, K_.fy);
    if (r.translation_parallax_px < o_.min_translation_parallax_px) {
      r.reason = "waiting for parallax from translation (" +
                 std::to_string(r.translation_parallax_px) + " px after removing the rotation)";
      return r;
    }
  }
  // The essential matrix must explain the correspondences (the homography alone cannot decide a
  // non-planar scene).
  if (e_good < o_.min_inlier_ratio * static_cast<double>(f0.size())) {
    r.reason = "too few inliers after recoverPose";
    return r;
  }
  r.success = true;
  r.reason = "initialised";
  return r;
}

double RotationFreeParallax(const std::vector<Eigen::Vector2d>& x0,
                            const std::vector<Eigen::Vector2d>& x1, double fx, double fy) {
  const size_t n = x0.size();
  if (n == 0) return 0;
  std::vector<Eigen::Vector3d> b0(n), b1(n);
  for (size_t i = 0; i < n; ++i) {
    b0[i] = Eigen::Vector3d(x0[i].x(), x0[i].y(), 1.0).normalized();
    b1[i] = Eigen::Vector3d(x1[i].x(), x1[i].y(), 1.0).normalized();
  }
  std::vector<bool> use(n, true);
  std::vector<double> res(n);
  double median = 0;
  for (int pass = 0; pass < 3; ++pass) {
    // Kabsch on the bearings: the rotation R minimising sum |b1 - R b0|^2 over the used pairs.
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < n; ++i)
      if (use[i]) M += b1[i] * b0[i].transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d q = R * b0[i];
      res[i] = q.z() > 1e-6
                   ? std::hypot((q.x() / q.z() - x1[i].x()) * fx, (q.y() / q.z() - x1[i].y()) * fy)
                   : 1e9;
    }
    std::vector<double> sorted;
    for (size_t i = 0; i < n; ++i)
      if (use[i]) sorted.push_back(res[i]);
    if (sorted.empty()) break;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    median = sorted[sorted.size() / 2];
    // Re-fit without the corners KLT lost (far beyond the typical residual).
    for (size_t i = 0; i < n; ++i) use[i] = res[i] <= std::max(3.0 * median, 2.0);
  }
  return median;
}

int TwoViewSupport(const SE3& T_1_0, const std::vector<Eigen::Vector2d>& x0,
                   const std::vector<Eigen::Vector2d>& x1, double threshold) {
  const Eigen::Matrix3d Rm = T_1_0.rotation();
  const Eigen::Vector3d tv = T_1_0.translation();
  const Eigen::Matrix3d Em = Hat(tv) * Rm;  // essential matrix [t]x·R
  const double thr2 = threshold * threshold;
  int n = 0;
  for (size_t i = 0; i < x0.size(); ++i) {
    const Eigen::Vector3d a(x0[i].x(), x0[i].y(), 1.0), b(x1[i].x(), x1[i].y(), 1.0);
    const Eigen::Vector3d Ea = Em * a, Etb = Em.transpose() * b;
    const double e = b.dot(Ea);
    const double den = Ea.x() * Ea.x() + Ea.y() * Ea.y() + Etb.x() * Etb.x() + Etb.y() * Etb.y();
    if (!(den > 0) || e * e / den > thr2) continue;  // Sampson distance (normalised units)
    // Cheirality: λ0·R·a − λ1·b = −t in least squares; both depths must be positive.
    const Eigen::Vector3d ra = Rm * a;
    Eigen::Matrix<double, 3, 2> A;
    A.col(0) = ra, A.col(1) = -b;
    const Eigen::Vector2d lam = (A.transpose() * A).ldlt().solve(-A.transpose() * tv);
    if (lam.x() > 0 && lam.y() > 0) ++n;
  }
  return n;
}

}  // namespace trailscope::depth_lsd
