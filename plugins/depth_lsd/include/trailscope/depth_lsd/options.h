// Every tunable number of the LSD-style SLAM core, with its default and where it comes from.
// Sources: "paper" = Silva, Mendonça, Santana (the trailscope paper's tuned LSD values);
// ECCV14 = Engel, Schöps, Cremers, "LSD-SLAM: Large-Scale Direct Monocular SLAM";
// ICCV13 = Engel, Sturm, Cremers, "Semi-dense visual odometry for a monocular camera";
// algorithms.md = /work/shared/design/algorithms.md ("depth_lsd"); "LSD" = the constant values
// LSD-SLAM documents for its own defaults (facts only, no code).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace trailscope::depth_lsd {

inline constexpr int kPyramidLevels = 5;  // levels 0..4 (algorithms.md)

enum class Initialization {
  kRandom,   // random inverse depth on the first frame (ECCV14 §3.4)
  kTwoView,  // wait for parallax, essential matrix (OpenCV) + epipolar stereo on the first frame
};

struct TrackerOptions {
  // Coarsest and finest pyramid level of SE(3) alignment (algorithms.md: 4 → 1; 0 optional).
  int coarsest_level = 4;
  int finest_level = 1;
  // Maximum LM iterations per level 0..4 (algorithms.md / LSD: 5, 20, 50, 100, 100).
  std::array<int, kPyramidLevels> max_iterations = {5, 20, 50, 100, 100};
  double lambda_initial = 0.0;  // LM damping at the start of each level (LSD starts undamped)
  double lambda_success_factor = 0.5;     // λ ← λ·0.5 after an accepted step (algorithms.md)
  double lambda_failure_factor = 2.0;     // λ ← λ·2 (or 0.2 if λ = 0) after a rejected step
  double lambda_min_after_failure = 0.2;  // λ used after a failure when λ was 0
  // Converged when the error ratio new/old exceeds this (LSD's convergenceEps 0.999 per level).
  double convergence_ratio = 0.999;
  // Stop a level after this many rejected steps in a row (the minimum is reached within noise;
  // LSD instead waits for the step to shrink below a size, which costs many evaluations).
  int max_consecutive_failures = 3;
  // Converged when the step norm falls below this (se(3) units).
  double min_step_norm = 1e-7;
  double huber_threshold = 1.5;  // Huber k on the variance-normalised residual (algorithms.md)
  // A residual counts as "good" when its variance-normalised magnitude is below this; tracking is
  // good when good/(good+bad) > min_good_ratio (algorithms.md: 0.5).
  double good_residual_threshold = 3.0;
  double min_good_ratio = 0.5;
  // "Enough pixels used": good residuals on the finest level divided by that level's pixel count
  // (LSD uses a similar good-per-all-pixels test).
  double min_good_per_pixel = 0.01;
  // Residuals larger than this (intensity units) never count as good (occlusions, new content).
  double max_abs_residual = 60.0;
  // Pixels within this many pixels of the border are not sampled (bilinear + gradient margin).
  int border = 2;
};

struct StereoOptions {
  double min_use_grad = 10.0;  // paper: 10 (LSD: 5). Level-0 gradient magnitude to get depth.
  // The gradient test uses the maximum over a (2r+1)² window around the pixel (LSD-SLAM tests the
  // 3x3 maximum, r = 1; 0 = the pixel's own gradient). r = 1 measured more coverage on trailsim at
  // no worse depth error and the same time (docs/notes/2026-12-14-depth-lsd-options.md).
  int candidate_grad_radius = 1;
  double camera_pixel_noise = 5.0;  // paper: 5 (LSD: 4). σ_I, intensity noise (grey levels).
  double search_sigmas = 2.0;       // search idepth ± 2σ (algorithms.md)
  double max_ssd = 1300.0;  // reject if SSD > max_ssd + ssd_grad_factor·sqrt(grad along line)
  double ssd_grad_factor = 20.0;  // (algorithms.md / LSD)
  double min_best_ratio = 1.5;  // best SSD must be 1.5× better than the second best (algorithms.md)
  double max_epl_length = 30.0;  // crop the epipolar search segment to this many pixels (LSD)
  double min_epl_length = 3.0;   // and extend it to at least this many (LSD)
  double min_epl_length_squared = 1.0;  // pixel-to-epipole distance² below which stereo is skipped
  double min_epl_grad_squared = 4.0;  // (gradient·epipolar direction)² must exceed this (LSD 2²)
  double min_epl_angle_squared =
      0.09;                  // cos² of gradient/epipolar angle must exceed this (LSD 0.3²)
  double sample_step = 1.0;  // epipolar sampling step (pixels)
  // ICCV13 §2.1.3 observation variance: σ² = α²·(sampling + geometric + photometric).
  double geometric_line_var = 1.0;  // σ_l², epipolar-line position error from pose error (px²)
  double photometric_factor =
      4.0;  // photometric term = factor·σ_I² / grad_along_line (algorithms.md)
  double sampling_var_subpixel = 0.05;  // sampling term ·step² with sub-pixel refinement (LSD)
  double sampling_var_integer = 0.5;    // ... and without
  double min_idepth = 1e-4;             // search range for new hypotheses (mean idepth is 1)
  double max_idepth = 20.0;             //   (nearest depth = 1/20 of the mean depth)
  // Epipolar search needs the new frame's camera centre at least this far from the keyframe's
  // (keyframe units: mean depth 1); smaller baselines carry no depth information.
  double min_baseline = 0.002;
  // A keyframe patch sampled 1 px apart must map to 0.7..1.4 px in the new frame (LSD's rescale
  // test): strong foreshortening breaks the 5-sample SSD.
  double min_rescale = 0.7;
  double max_rescale = 1.4;
  // Search points must lie at least this far in front of the new camera (keyframe units).
  double min_point_depth = 0.05;
  // Epipolar crop used by the two-view initialisation, whose disparities are large.
  double init_max_epl_length = 100.0;
};

struct FilterOptions {
  double succ_var_inflation = 1.01;  // prediction inflates σ² by 1% before fusion (algorithms.md)
  double fail_var_inflation = 1.1;   // inconsistent observation: σ² ×1.1 (algorithms.md)
  double max_var = 0.25;  // drop a hypothesis whose σ² exceeds this (algorithms.md: 0.25)
  double consistency_sigmas = 2.0;  // observation inconsistent when |Δ| > k·sqrt(σ²_obs + σ²_prior)
  int validity_increment = 5;      // +5 on success (algorithms.md)
  int validity_decrement = 5;      // −5 on a failed match (algorithms.md)
  int validity_max = 20;           // cap (LSD: 5 + a gradient-dependent bonus; fixed here)
  int validity_initial = 5;        // a new hypothesis from stereo starts here
  double random_init_var = 0.125;  // σ² of random initial depths (LSD: 0.5·max var)
  double random_init_min = 0.5;    // random idepth ~ U[0.5, 1.5) (ECCV14: random with large σ)
  double random_init_range = 1.0;
  int random_init_validity = 20;  // random hypotheses start trusted so tracking can use them
};

struct RegularizationOptions {
  double depth_smoothing_factor = 5.0;  // paper: 5 (LSD: 1). Larger → more smoothing.
  double reg_dist_var_base = 0.075;  // spatial var per px² = (base·factor)² (LSD's REG_DIST_VAR)
  int radius = 2;                    // 5x5 window (algorithms.md)
  double outlier_sigmas = 2.0;       // neighbours further than this (in σ) are not averaged
  int min_valid_neighbours = 2;      // isolated hypotheses (fewer neighbours) are dropped
  // Implementation switch, same results: below this fraction of valid pixels the 5x5 pass visits
  // only valid pixels (cost ∝ hypotheses), above it the branch-free whole-image pass is faster
  // (the dense pass costs the same whatever the density; 0.2 from timings,
  // docs/notes/2026-12-14-depth-lsd-options.md).
  double sparse_below_fraction = 0.2;
  // Hole filling: an empty pixel (window-maximum gradient ≥ hole_fill_min_grad) whose window's
  // hypotheses have validity counters summing to more than this gets their inverse-variance
  // weighted mean, with random_init_var and validity 0 (LSD-SLAM's VAL_SUM_MIN_FOR_CREATE, 30:
  // e.g. seven fresh stereo hypotheses at validity 5, or two confirmed ones). Filled pixels add 0,
  // so the map grows only around what stereo has confirmed (counting filled pixels would let the
  // map grow a ring per update once filling runs after every update;
  // docs/notes/2026-12-14-depth-lsd-options.md).
  int hole_fill_min_validity_sum = 30;
  double hole_fill_min_grad = 5.0;  // gradient needed for a hole to be filled (LSD min grad)
  // (Both gradient tests here and keyframe.propagation_min_grad use the window maximum of the
  // stereo candidate test, as LSD-SLAM tests its "max gradient" image.)
  // Fill holes (then regularise) after every depth update, not only on a new keyframe: LSD-SLAM
  // fills holes and regularises after each stereo update of its keyframe, so a surface seen by
  // stereo on a few pixels grows into its textured neighbourhood and the filled pixels that are
  // stereo candidates are confirmed or dropped by the next observations. (algorithms.md lists hole
  // filling under "on a new keyframe" only; that is kept too. On trailsim it about doubles the
  // coverage at a slightly larger depth error: docs/notes/2026-12-14-depth-lsd-options.md.)
  bool fill_holes_every_update = true;
};

struct KeyframeOptions {
  double kf_usage_weight = 6.0;                  // paper: 6 (LSD: 4)
  double kf_dist_weight = 16.0;                  // paper: 16 (LSD: 3)
  int initialization_phase_count = 5;            // threshold min(0.2 + 0.8·N/5, 1) (algorithms.md)
  double initialization_threshold_factor = 0.7;  // ×0.7 while N < 5
  double threshold_base = 0.2;
  // Propagation to the new keyframe.
  double propagation_max_intensity_diff = 40.0;  // reject a carried depth whose pixel changed more
  // Drop a carried depth that lands on a new-keyframe pixel whose level-0 gradient (maximum over
  // the stereo candidate window, as LSD-SLAM tests it) is below this (LSD's own minimum gradient
  // 5, = hole_fill_min_grad): depths on flat pixels are never observed again, and stale ones
  // accumulate. 0 keeps them all. 5 measured the lowest depth error on trailsim, between 10 and 0
  // (docs/notes/2026-12-14-depth-lsd-options.md).
  double propagation_min_grad = 5.0;
  // Propagate only hypotheses whose validity counter is at least this: a hole-filled depth that
  // stereo never confirmed (validity 0) is not carried to the next keyframe, where it would sit on
  // pixels no later observation corrects (the stale-depth pile-up of root cause 2 in README.md);
  // the new keyframe fills its holes again from confirmed neighbours. 0 propagates all (LSD-SLAM).
  int propagation_min_validity = 1;
  double propagation_occlusion_sigmas =
      2.0;  // two hypotheses on one pixel differ by > k·σ → keep nearer
  double min_mean_idepth_pixels = 100;   // need this many depths to rescale; else keep scale
  int min_frames_between_keyframes = 1;  // frames tracked on a keyframe before it can be replaced
};

struct GraphOptions {
  bool enabled = true;
  int neighbours = 3;  // Sim(3) constraints from a finished keyframe to this many earlier ones
  // Sim(3) alignment between keyframes (photometric + inverse-depth residuals, ECCV14 §3.3).
  int coarsest_level = 4;
  int finest_level = 2;  // LSD goes to level 1; level 2 is 4x cheaper and enough for a constraint
  double depth_residual_weight = 1.0;  // weight of inverse-depth residuals relative to photometric
  double min_good_ratio = 0.6;         // accept a constraint only when tracking is this good
  // Prior σ of an edge (the graph is weighted, not the alignment's covariance).
  double translation_sigma = 0.02;  // keyframe units
  double rotation_sigma = 0.005;    // radians
  double log_scale_sigma = 0.01;
  int max_iterations = 20;  // Ceres iterations per optimisation
  // A keyframe is final when it is at least this many keyframes older than the active one and the
  // last optimisation moved it less than final_motion (translation, keyframe units) — it is then
  // held constant in the graph.
  int final_after_keyframes = 4;
  double final_motion = 1e-3;
  double revision_motion = 1e-4;  // a graph move above this gives the keyframe a new revision
};

struct RelocalizationOptions {
  int max_candidates_per_frame = 4;  // keyframes tried per lost frame (most recent first, cycling)
  double min_good_ratio = 0.7;       // stricter than tracking so a relocalisation is trusted
};

struct TwoViewOptions {
  int max_corners = 400;             // goodFeaturesToTrack corners on the first frame
  double corner_quality = 0.01;      // goodFeaturesToTrack qualityLevel (OpenCV's usual value)
  double corner_min_distance = 8.0;  // goodFeaturesToTrack minDistance (px)
  double ransac_confidence = 0.999;  // findEssentialMat RANSAC confidence
  double min_parallax_px = 12.0;     // median KLT displacement before trying the essential matrix
  // Median displacement left once the best pure rotation is taken out (what depth comes from,
  // RotationFreeParallax): below it the start waits, however far the corners moved, so a still or
  // rotating camera does not start on made-up depth (issue 22; a synthetic pure rotation leaves
  // almost none, real lenses about a pixel of calibration error). 2 px was chosen on TUM fr1_rpy
  // and the synthetic corridor of robustness_test (docs/notes/2026-12-14-depth-lsd-options.md).
  double min_translation_parallax_px = 2.0;
  // When fewer than this fraction of the first frame's corners are still tracked, the wait starts
  // again from the current frame (the view has moved on; issue 22, TUM fr1_rpy).
  double min_corner_fraction = 0.5;
  double ransac_threshold_px = 1.0;
  double min_inlier_ratio = 0.6;
  // Planar-scene ambiguity (essential matrix vs the homography's twin solutions, see
  // two_view_init.cpp): candidates with at least candidate_min_support of the best correspondence
  // support each run the semi-dense epipolar stereo of the first frame; the motion under which the
  // largest fraction of searched pixels finds a match (SSD and uniqueness tests) wins. A wrong
  // motion's epipolar lines miss the true match of every pixel off the dominant plane. When a
  // motion whose translation direction differs by more than ambiguity_angle_deg comes within
  // ambiguity_margin of the winner's fraction, wait for more parallax; a homography candidate
  // within that angle of the essential matrix's motion defers to it. (Values chosen here from
  // trailsim curved/slope, the synthetic corridor and the castle/tsukuba sequences: correct vs
  // twin fractions differed by 0.012–0.06; ORB-SLAM uses a similar "clearly best" rule for its
  // homography solutions, Mur-Artal et al. 2015.)
  double candidate_min_support = 0.8;
  double ambiguity_margin = 0.005;
  double ambiguity_angle_deg = 25.0;
  // After this many frames without a start, the newest frame becomes the first frame and the wait
  // starts over (not the random-depth start, which would report `ok` on a still or rotating
  // camera).
  int max_wait_frames = 60;
};

struct LsdOptions {
  TrackerOptions tracker;
  StereoOptions stereo;
  FilterOptions filter;
  RegularizationOptions regularization;
  KeyframeOptions keyframe;
  GraphOptions graph;
  RelocalizationOptions relocalization;
  TwoViewOptions two_view;
  Initialization initialization = Initialization::kRandom;
  // Tracking initial guess: constant velocity from the previous two frames (falls back to the last
  // pose when that fails). False: last pose only (LSD).
  bool use_motion_model = true;
  // Random initialisation: while the first keyframe has had fewer depth updates than this, a
  // tracking result that is not "good" is still used (the random depth cannot explain the image
  // yet) and the state reads `initializing`. 0 disables the phase.
  int initialization_phase_updates = 8;

  bool IsValid(std::string* error) const;
};

}  // namespace trailscope::depth_lsd
