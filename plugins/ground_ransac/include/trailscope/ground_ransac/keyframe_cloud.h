// Back-projection of a keyframe's confident inverse depth into a point cloud (algorithms.md,
// "ground_ransac / Cloud").
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/keyframe_view.h"

namespace trailscope::ground_ransac {

struct BackProjectionOptions {
  // Confidence test (algorithms.md: skip σ²·d⁴ > 10⁻³ relative to the keyframe's scale). The
  // variance σ² is that of the inverse depth ρ = 1/d; first-order propagation gives the depth
  // variance σ_d² = σ²·d⁴. "Relative to the keyframe's scale" is made precise as: divided by D²,
  // where D = 1 / (mean inverse depth of the keyframe's valid pixels). LSD-SLAM rescales each
  // keyframe to mean inverse depth 1, so for its keyframes D = 1 and the rule is the paper's
  // literal one; for any other source it is scale invariant (depth ×k, σ² ×1/k² leave σ²·d⁴/D²
  // unchanged). A pixel is kept when σ²·d⁴ / D² <= max_relative_depth_variance. <= 0 disables the
  // test.
  double max_relative_depth_variance = 1e-3;
  // What the confidence test bounds. kDepth: the depth variance σ²·d⁴ (algorithms.md, LSD-SLAM's
  // point-cloud viewer). kHeight (default): the variance of the point's height above the ground,
  // σ²·d⁴·(n·r̂)², with r̂ the unit ray and n the ground normal in the keyframe's camera — with the
  // same threshold. Why not the paper's: ground_ransac uses a depth only (a) to place the point
  // along its ray, which is all the obstacle mask needs (a depth error does not move the pixel),
  // and (b) for its height above the ground, whose error is the depth error times |n·r̂|. Bounding
  // the depth error instead rejects every far point however well it is known: with a floor of
  // σ = 1e-3 1/m (depth_oracle's exact depth) the paper's rule drops the far half of trailsim's
  // obstacle pixels (docs/notes/2026-12-14-ground-ransac-options.md). Looking straight down
  // (n·r̂ = 1) the two rules are the same, so kHeight never rejects a point the paper keeps.
  // Without a ground normal (no plane yet) kHeight falls back to kDepth.
  enum class ConfidenceRule { kDepth, kHeight };
  ConfidenceRule confidence_rule = ConfidenceRule::kHeight;

  // LSD-style neighbour support, applied to semi-dense keyframes only (algorithms.md): a pixel is
  // kept if at least `min_neighbour_support` of the `support_window` x `support_window` pixels
  // around it (itself included) have an inverse depth within `support_sigmas` standard deviations
  // of its own, σ of the difference: |ρ_n − ρ| <= k·sqrt(σ² + σ_n²) (with no variance map, each σ
  // is 5% of the inverse depth). Isolated semi-dense estimates are mostly wrong matches; sparse
  // keyframes skip this test (it would remove every isolated feature) and dense ones do not need
  // it.
  bool neighbour_support_for_semi_dense = true;
  int support_window = 3;         // 3x3 = 9 pixels (algorithms.md "7 of 9")
  int min_neighbour_support = 7;  // algorithms.md
  double support_sigmas = 2.0;    // algorithms.md "within 2σ"

  bool IsValid(std::string* error) const;
};

struct BackProjectionStats {
  int pixels_with_depth = 0;     // finite, positive inverse depth
  int rejected_variance = 0;     // failed the confidence test
  int rejected_support = 0;      // failed the neighbour-support test
  int points = 0;                // kept
  double reference_depth = 0.0;  // D = 1 / mean inverse depth (0 when no pixel has depth)
};

// X = ((u − cx)/fx, (v − cy)/fy, 1) / ρ for every confident pixel, in the keyframe's camera frame.
// Throws std::invalid_argument on malformed input (see KeyframeView::IsValid).
// `ground_normal` (optional, unit, in the keyframe's camera frame): the normal the kHeight
// confidence rule uses; without it the rule is kDepth.
std::vector<Eigen::Vector3f> BackProjectKeyframe(const KeyframeView& keyframe,
                                                 const BackProjectionOptions& options,
                                                 BackProjectionStats* stats = nullptr,
                                                 const Eigen::Vector3d* ground_normal = nullptr);

}  // namespace trailscope::ground_ransac
