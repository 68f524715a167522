// detector_swarm node: maps ports and parameters onto its two framework-free models, chosen by
// `model`: `wedge` (default; trail_wedge's contrast-wedge tracker, docs/detection.md) and `paper`
// (the SwarmDetector core: Santana et al. 2013 with the 3-D extensions of Silva et al.). Every
// option of either core is a parameter; defaults come from the cores' Options structs.
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <memory>
#include <opencv2/imgproc.hpp>

#include "trailscope/detector_swarm/swarm_detector.h"
#include "trailscope/trail_wedge/wedge_tracker.h"

namespace trailscope::detector_swarm {
namespace {

using O = SwarmOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    // Conspicuity (algorithms.md, "Conspicuity").
    b.integer(
        "work_width", [](O& o) -> int& { return o.conspicuity.work_width; }, 32, 4096,
        "saliency works on frames resized to this width");
    b.integer(
        "work_height", [](O& o) -> int& { return o.conspicuity.work_height; }, 24, 4096,
        "... and this height");
    b.integer(
        "pyramid_levels", [](O& o) -> int& { return o.conspicuity.pyramid_levels; }, 3, 12,
        "Gaussian pyramid levels (Itti: 9)");
    b.real(
        "intensity_gate", [](O& o) -> double& { return o.conspicuity.intensity_gate; }, 0, 1,
        "colour maps are 0 where I <= gate*max(I)");
    b.real(
        "colour_gain", [](O& o) -> double& { return o.conspicuity.colour_gain; }, 0, 1e4,
        "R, G, B, Y are scaled by this and saturated to 0..255");
    b.flag(
        "yellow_half_abs_rg", [](O& o) -> bool& { return o.conspicuity.yellow_half_abs_rg; },
        "Y uses |r-g|/2 (Itti's paper) instead of |r-g| (authors' code)");
    b.choice(
        "normaliser", [](O& o) -> Normaliser& { return o.conspicuity.normaliser; },
        std::vector<std::pair<std::string, Normaliser>>{
            {"trail_biased", Normaliser::kTrailBiased},
            {"itti", Normaliser::kItti},
            {"trail_biased_top", Normaliser::kTrailBiasedTop}},
        "N(.): gain ((255-m)/255)^p with m the trail-biased mean (sqrt(row/height) weights) or "
        "Itti's mean of the other local maxima");
    b.real(
        "normaliser_exponent", [](O& o) -> double& { return o.conspicuity.normaliser_exponent; },
        0.1, 64,
        "exponent p of N(.)'s gain ((255-m)/255)^p (papers: 2; default 8, see conspicuity.h)");
    b.integer(
        "conspicuity_median", [](O& o) -> int& { return o.conspicuity.median_ksize; }, 1, 9,
        "median filter on conspicuity maps (odd)");
    // Learned appearance.
    b.integer(
        "learning_frames", [](O& o) -> int& { return o.appearance.learning_frames; }, 0, 100000,
        "frames of the bottom-up learning phase");
    b.real(
        "sample_field_threshold",
        [](O& o) -> double& { return o.appearance.sample_field_threshold; }, 0, 1,
        "normalised field threshold for the appearance sample (240/255)");
    b.integer(
        "flood_range", [](O& o) -> int& { return o.appearance.flood_range; }, 0, 255,
        "flood-fill range around the seed saliency");
    b.integer(
        "histogram_bins", [](O& o) -> int& { return o.appearance.histogram_bins; }, 2, 64,
        "c1c2c3 histogram bins per axis");
    b.real(
        "histogram_blend", [](O& o) -> double& { return o.appearance.histogram_blend; }, 0, 1,
        "weight of a new sample's histogram in the running one");
    b.real(
        "score_smoothing", [](O& o) -> double& { return o.appearance.score_smoothing; }, 0, 1,
        "top-down score s <- k*s + (1-k)*s_new");
    b.flag(
        "learn_in_learning_phase",
        [](O& o) -> bool& { return o.appearance.learn_in_learning_phase; },
        "learn the appearance from frame 0 (off: only after the learning phase, authors' code)");
    b.flag(
        "first_sample_initialises",
        [](O& o) -> bool& { return o.appearance.first_sample_initialises; },
        "the first appearance sample sets histogram and scores (authors' code)");
    b.flag(
        "sample_on_topdown", [](O& o) -> bool& { return o.appearance.sample_on_topdown; },
        "flood-fill the sample on the previous top-down saliency (authors' code)");
    // Agents.
    b.flag(
        "launch_pheromone_max", [](O& o) -> bool& { return o.agents.launch_pheromone_max; },
        "launch test uses the window maximum of the pheromone (authors' code), not the mean");
    b.choice(
        "frame_pheromone",
        [](O& o) -> AgentOptions::FramePheromone& { return o.agents.frame_pheromone; },
        std::vector<std::pair<std::string, AgentOptions::FramePheromone>>{
            {"deposits", AgentOptions::FramePheromone::kDeposits},
            {"walk_maps", AgentOptions::FramePheromone::kWalkMaps}},
        "the field's input P from the agents' own deposits (authors' code) or from the walk maps "
        "that carry the field feedback");
    b.integer(
        "agents_per_map", [](O& o) -> int& { return o.agents.agents_per_map; }, 0, 10000,
        "p-ants per map per frame");
    b.integer(
        "launch_x_min", [](O& o) -> int& { return o.agents.launch_x_min; }, 0, 1000,
        "launch column range, 80x60 map pixels");
    b.integer(
        "launch_x_max", [](O& o) -> int& { return o.agents.launch_x_max; }, 0, 1000,
        "upper end of the launch column range");
    b.integer(
        "launch_y_min", [](O& o) -> int& { return o.agents.launch_y_min; }, 0, 1000,
        "launch row range, map pixels");
    b.integer(
        "launch_y_max", [](O& o) -> int& { return o.agents.launch_y_max; }, 0, 1000,
        "upper end of the launch row range");
    b.integer(
        "launch_window", [](O& o) -> int& { return o.agents.launch_window; }, 1, 79,
        "window averaged over the bottom rows at a launch point");
    b.real(
        "phi_initial", [](O& o) -> double& { return o.agents.phi_initial; }, 0, 1,
        "launch mix of pheromone vs conspicuity, start");
    b.real(
        "phi_step", [](O& o) -> double& { return o.agents.phi_step; }, 0, 1,
        "phi grows by this per colour ant");
    b.real(
        "phi_max", [](O& o) -> double& { return o.agents.phi_max; }, 0, 1,
        "phi stops growing here");
    b.integer(
        "max_launch_rejections", [](O& o) -> int& { return o.agents.max_launch_rejections; }, 0,
        1000000, "accept a launch point anyway after this many rejections");
    b.integer(
        "step_px", [](O& o) -> int& { return o.agents.step_px; }, 1, 20,
        "agent step length, map pixels");
    b.choice(
        "region_sampling", [](O& o) -> RegionSampling& { return o.agents.region_sampling; },
        std::vector<std::pair<std::string, RegionSampling>>{
            {"twelve_neighbours", RegionSampling::kTwelveNeighbours},
            {"sector_rays", RegionSampling::kSectorRays}},
        "how a region's value is sampled: 12 samples shared out (authors' code) or 12 per region");
    b.integer(
        "max_steps", [](O& o) -> int& { return o.agents.max_steps; }, 1, 10000,
        "steps per agent at most");
    b.real(
        "weight_greedy", [](O& o) -> double& { return o.agents.weight_greedy; }, 0, 10,
        "vote weight: region value");
    b.real(
        "weight_track", [](O& o) -> double& { return o.agents.weight_track; }, 0, 10,
        "vote weight: similarity to the running mean of visited values");
    b.real(
        "weight_centre", [](O& o) -> double& { return o.agents.weight_centre; }, 0, 10,
        "vote weight: stay equidistant to the edges");
    b.real(
        "weight_commit", [](O& o) -> double& { return o.agents.weight_commit; }, 0, 10,
        "vote weight: keep the previous direction");
    b.real(
        "weight_ahead", [](O& o) -> double& { return o.agents.weight_ahead; }, 0, 10,
        "vote weight: prefer up");
    b.real(
        "random_initial", [](O& o) -> double& { return o.agents.random_initial; }, 0, 10,
        "random vote rho, start");
    b.real(
        "random_decay", [](O& o) -> double& { return o.agents.random_decay; }, 0, 1,
        "rho decays by this factor per step");
    b.real(
        "centre_edge_delta", [](O& o) -> double& { return o.agents.centre_edge_delta; }, 0, 255,
        "an edge is the first pixel differing by this from the agent's");
    b.real(
        "vote_share", [](O& o) -> double& { return o.agents.vote_share; }, 0, 1,
        "move score = share*votes + (1-share)*pheromone/255");
    b.real(
        "h_max_learning", [](O& o) -> double& { return o.agents.h_max_learning; }, 0, 1000,
        "h_max during the learning phase, map pixels");
    b.real(
        "h_max", [](O& o) -> double& { return o.agents.h_max; }, 0, 1000,
        "h_max after learning (2-D), map pixels");
    b.choice(
        "h_max_mode", [](O& o) -> HmaxMode& { return o.agents.h_max_mode; },
        std::vector<std::pair<std::string, HmaxMode>>{{"distance", HmaxMode::kDistanceFromLaunch},
                                                      {"row", HmaxMode::kImageRow}},
        "h_max as a distance from the launch point (authors' code) or an image row (paper)");
    b.real(
        "epsilon", [](O& o) -> double& { return o.agents.epsilon; }, 0, 1e6,
        "no deposit when the reward is below this");
    b.real(
        "deposit_gain", [](O& o) -> double& { return o.agents.deposit_gain; }, 0, 100,
        "deposit = gain*R + base (2/255)");
    b.real(
        "deposit_base", [](O& o) -> double& { return o.agents.deposit_base; }, 0, 1000,
        "deposit base amount (2)");
    b.integer(
        "lateral_spread", [](O& o) -> int& { return o.agents.lateral_spread; }, 0, 40,
        "deposit spread k in [-s, s] across the path");
    b.real(
        "lateral_decay", [](O& o) -> double& { return o.agents.lateral_decay; }, 0, 1,
        "deposit weight max(0, 1 - decay*|k|)");
    b.real(
        "cross_deposit", [](O& o) -> double& { return o.agents.cross_deposit; }, 0, 1,
        "fraction deposited into the other modality's map");
    b.real(
        "field_feedback", [](O& o) -> double& { return o.agents.field_feedback; }, 0, 1,
        "next frame's pheromone starts at this*255*F");
    b.integer(
        "pheromone_blur", [](O& o) -> int& { return o.agents.pheromone_blur_ksize; }, 1, 31,
        "Gaussian blur of the frame pheromone (odd)");
    // Neural field.
    b.real(
        "tau", [](O& o) -> double& { return o.field.tau; }, 0, 1, "field time constant");
    b.real(
        "decay_gain", [](O& o) -> double& { return o.field.decay_gain; }, 0, 100,
        "F <- F - decay*tau*F + ...");
    b.real(
        "lateral_gain", [](O& o) -> double& { return o.field.lateral_gain; }, 0, 100,
        "... + lateral*tau*(G25*F - G91*F) ...");
    b.real(
        "input_gain", [](O& o) -> double& { return o.field.input_gain; }, 0, 100,
        "... + input*tau*G11*(P/255)");
    b.integer(
        "excite_ksize", [](O& o) -> int& { return o.field.excite_ksize; }, 1, 301,
        "excitation kernel size (25)");
    b.integer(
        "inhibit_ksize", [](O& o) -> int& { return o.field.inhibit_ksize; }, 1, 301,
        "inhibition kernel size (91)");
    b.integer(
        "input_ksize", [](O& o) -> int& { return o.field.input_ksize; }, 1, 301,
        "input kernel size (11)");
    b.flag(
        "clip_field", [](O& o) -> bool& { return o.field.clip; },
        "clip F to [0, 1] (the paper's text; off = the authors' code)");
    // Motion compensation.
    b.flag(
        "motion_compensation", [](O& o) -> bool& { return o.motion_compensation; },
        "warp the field with the frame-to-frame homography");
    b.integer(
        "motion_max_corners", [](O& o) -> int& { return o.motion.max_corners; }, 4, 10000,
        "corners tracked at 160x120");
    b.real(
        "motion_quality", [](O& o) -> double& { return o.motion.quality_level; }, 0, 1,
        "corner quality level");
    b.real(
        "motion_min_distance", [](O& o) -> double& { return o.motion.min_distance; }, 0, 100,
        "corner minimum distance, px");
    b.integer(
        "lk_window", [](O& o) -> int& { return o.motion.lk_window; }, 3, 101,
        "Lucas-Kanade window");
    b.integer(
        "lk_levels", [](O& o) -> int& { return o.motion.lk_levels; }, 1, 10, "pyramid levels");
    b.real(
        "lk_max_error", [](O& o) -> double& { return o.motion.max_error; }, 0, 1e6,
        "tracks with a larger LK error are dropped");
    b.real(
        "lk_max_motion", [](O& o) -> double& { return o.motion.max_motion; }, 0, 1000,
        "tracks moving more than this (px) are dropped");
    b.integer(
        "min_tracks", [](O& o) -> int& { return o.motion.min_tracks; }, 4, 10000,
        "fewer tracks: leave the field as it is");
    b.flag(
        "homography_ransac", [](O& o) -> bool& { return o.motion.ransac; },
        "fit the homography with RANSAC instead of least squares");
    // Hypothesis.
    b.real(
        "hypothesis_threshold", [](O& o) -> double& { return o.hypothesis.threshold; }, 0, 1,
        "region: F > t * max F");
    b.choice(
        "hypothesis_reference", [](O& o) -> ThresholdReference& { return o.hypothesis.reference; },
        std::vector<std::pair<std::string, ThresholdReference>>{
            {"maximum", ThresholdReference::kMaximum},
            {"stretched", ThresholdReference::kStretched}},
        "threshold against max F (conventions.md) or the min-max stretched field");
    b.real(
        "min_peak", [](O& o) -> double& { return o.hypothesis.min_peak; }, 0, 1e6,
        "trail.valid needs a peak above this");
    // The 3-D extensions (the paper's contribution).
    b.choice(
        "obstacle_combination",
        [](O& o) -> ObstacleCombination& { return o.obstacles.combination; },
        std::vector<std::pair<std::string, ObstacleCombination>>{
            {"multiply", ObstacleCombination::kMultiply}, {"add", ObstacleCombination::kAdd}},
        "reward with obstacles: R*sqrt(1-o/m) (authors' code) or R + sqrt(1-o/m) (paper's text)");
    b.real(
        "gamma", [](O& o) -> double& { return o.obstacles.field_attenuation; }, 0, 1,
        "F <- gamma*F on obstacle pixels before the update");
    b.integer(
        "mask_median", [](O& o) -> int& { return o.obstacles.mask_median_ksize; }, 1, 15,
        "median on the obstacle mask (odd)");
    b.flag(
        "modulate_deposit", [](O& o) -> bool& { return o.obstacles.modulate_deposit; },
        "3-D: obstacle-count modulated deposit");
    b.flag(
        "attenuate_field", [](O& o) -> bool& { return o.obstacles.attenuate_field; },
        "3-D: field attenuation on obstacles");
    b.flag(
        "adapt_h_max", [](O& o) -> bool& { return o.obstacles.adapt_h_max; },
        "3-D: h_max from the camera pitch");
    b.choice(
        "h_max_source", [](O& o) -> HmaxSource& { return o.obstacles.h_max_source; },
        std::vector<std::pair<std::string, HmaxSource>>{{"pitch", HmaxSource::kPitchLinear},
                                                        {"horizon", HmaxSource::kHorizonRow}},
        "3-D h_max = base + per_rad*pitch, or from the ground plane's horizon row");
    b.real(
        "h_max_base", [](O& o) -> double& { return o.obstacles.h_max_base; }, 0, 1000,
        "h_max = base + per_rad*pitch (30)");
    b.real(
        "h_max_per_rad", [](O& o) -> double& { return o.obstacles.h_max_per_rad; }, -1000, 1000,
        "h_max slope per radian of pitch (20)");
    return b;
  }();
  return b;
}

using W = trail_wedge::WedgeDetectorOptions;

const cv::Size kFieldSize(80, 60);  // TrailEstimate's field grid

// The wedge model's options, every name prefixed `wedge_` (trail_wedge's headers say why each is
// what it is).
const OptionBinder<W>& wedge_binder() {
  static const OptionBinder<W> b = [] {
    OptionBinder<W> b;
    b.integer(
        "wedge_work_width", [](W& o) -> int& { return o.features.work_width; }, 16, 4096,
        "appearance channels are computed at this width");
    b.integer(
        "wedge_work_height", [](W& o) -> int& { return o.features.work_height; }, 12, 4096,
        "... and this height");
    b.real(
        "wedge_smoothing_sigma", [](W& o) -> double& { return o.features.smoothing_sigma; }, 0, 20,
        "Gaussian smoothing of every channel, working pixels");
    b.integer(
        "wedge_texture_scale", [](W& o) -> int& { return o.features.texture_scale; }, 1, 8,
        "texture (local grey std) is computed at this multiple of the working size");
    b.integer(
        "wedge_texture_window", [](W& o) -> int& { return o.features.texture_window; }, 2, 31,
        "texture window side");
    b.integer(
        "wedge_obstacle_median", [](W& o) -> int& { return o.features.obstacle_median; }, 1, 15,
        "median filter on the obstacle mask (odd)");
    b.flag(
        "wedge_exclude_obstacles", [](W& o) -> bool& { return o.features.exclude_obstacles; },
        "appearance statistics over non-obstacle pixels only");
    b.integer(
        "wedge_appearance_bins", [](W& o) -> int& { return o.features.appearance_bins; }, 0,
        trail_wedge::kMaxAppearanceBins,
        "bins per L*, a*, b* channel of the rarity histograms, edges at the frame's quantiles "
        "(0: none; 1 is refused)");
    b.real(
        "wedge_flank_width", [](W& o) -> double& { return o.score.flank_width; }, 0.01, 4,
        "each flank's width, fraction of the interior's width on its row");
    b.real(
        "wedge_top_skip", [](W& o) -> double& { return o.score.top_skip; }, 0, 0.99,
        "rows nearest the apex not scored, fraction of the wedge's height");
    b.integer(
        "wedge_row_step", [](W& o) -> int& { return o.score.row_step; }, 1, 16,
        "every row_step-th row is scored");
    b.integer(
        "wedge_bands", [](W& o) -> int& { return o.score.bands; }, 1, trail_wedge::kMaxBands,
        "scored rows split into this many bands from near to far");
    b.choice(
        "wedge_measure", [](W& o) -> trail_wedge::ContrastMeasure& { return o.score.measure; },
        std::vector<std::pair<std::string, trail_wedge::ContrastMeasure>>{
            {"bhattacharyya", trail_wedge::ContrastMeasure::kBhattacharyya},
            {"fisher", trail_wedge::ContrastMeasure::kFisher}},
        "contrast per channel: 4 D_B of two Gaussians, or Fisher's mean term alone");
    b.real(
        "wedge_lightness_weight", [](W& o) -> double& { return o.score.lightness_weight; }, 0, 100,
        "contrast weight of L*");
    b.real(
        "wedge_colour_weight", [](W& o) -> double& { return o.score.colour_weight; }, 0, 100,
        "contrast weight of a* and of b*");
    b.real(
        "wedge_texture_weight", [](W& o) -> double& { return o.score.texture_weight; }, 0, 100,
        "contrast weight of texture");
    b.real(
        "wedge_saturation_weight", [](W& o) -> double& { return o.score.saturation_weight; }, -100,
        100, "signed prior: the trail less saturated than its flanks");
    b.real(
        "wedge_smoothness_weight", [](W& o) -> double& { return o.score.smoothness_weight; }, -100,
        100, "signed prior: the trail smoother than its flanks");
    b.real(
        "wedge_min_flank_fraction", [](W& o) -> double& { return o.score.min_flank_fraction; }, 0,
        1, "a side counts when its flank has this fraction of the interior's pixels");
    b.real(
        "wedge_one_sided_weight", [](W& o) -> double& { return o.score.one_sided_weight; }, 0, 1,
        "score factor when only one side is seen");
    b.real(
        "wedge_verge_similarity_weight",
        [](W& o) -> double& { return o.score.verge_similarity_weight; }, 0, 100,
        "contrast times 1 + this x likeness of the two verges (0: off)");
    b.real(
        "wedge_one_sided_verge_similarity",
        [](W& o) -> double& { return o.score.one_sided_verge_similarity; }, 0, 1,
        "the verges' likeness taken for a wedge with one side seen");
    b.real(
        "wedge_rarity_exponent", [](W& o) -> double& { return o.score.rarity_exponent; }, 0, 100,
        "score times rarity^this, rarity = 1 - Bhattacharyya coefficient of the interior's and "
        "the rest of its rows' appearance histograms (0: off)");
    b.integer(
        "wedge_rarity_row_step", [](W& o) -> int& { return o.score.rarity_row_step; }, 1, 64,
        "the rarity histograms from every this-th row");
    b.real(
        "wedge_min_area", [](W& o) -> double& { return o.score.min_area; }, 0, 0.99,
        "wedges covering less of the image are scaled down in proportion");
    b.real(
        "wedge_obstacle_exponent", [](W& o) -> double& { return o.score.obstacle_exponent; }, 0,
        100, "score times (1 - obstacle excess)^exponent (0: obstacles ignored)");
    b.flag(
        "wedge_relative_obstacles", [](W& o) -> bool& { return o.score.relative_obstacles; },
        "obstacle excess = interior fraction minus the flanks' (off: the interior's fraction)");
    b.real(
        "wedge_memory_weight", [](W& o) -> double& { return o.score.memory_weight; }, 0, 100,
        "weight of the similarity to the remembered trail appearance");
    b.integer(
        "wedge_initial_samples", [](W& o) -> int& { return o.tracker.initial_samples; }, 1, 1000000,
        "random wedges on the first frame and after a loss");
    b.integer(
        "wedge_initial_refined", [](W& o) -> int& { return o.tracker.initial_refined; }, 1, 1000,
        "the best distinct ones refined");
    b.integer(
        "wedge_local_samples", [](W& o) -> int& { return o.tracker.local_samples; }, 0, 100000,
        "wedges sampled around the last one per frame");
    b.integer(
        "wedge_global_samples", [](W& o) -> int& { return o.tracker.global_samples; }, 0, 100000,
        "wedges sampled anywhere per frame");
    b.real(
        "wedge_switch_margin", [](W& o) -> double& { return o.tracker.switch_margin; }, 1, 100,
        "the global winner replaces the tracked wedge when it scores this many times better");
    b.real(
        "wedge_local_spread_u", [](W& o) -> double& { return o.tracker.local_spread_u; }, 1e-4, 1,
        "local sampling spread, fraction of the width");
    b.real(
        "wedge_local_spread_v", [](W& o) -> double& { return o.tracker.local_spread_v; }, 1e-4, 1,
        "local sampling spread, fraction of the height");
    b.integer(
        "wedge_refine_levels", [](W& o) -> int& { return o.tracker.refine_levels; }, 0, 10,
        "coordinate-ascent step halvings");
    b.real(
        "wedge_max_apex", [](W& o) -> double& { return o.tracker.max_apex; }, 0, 0.9,
        "the apex lies at most this fraction of the height down the image (without a ground "
        "plane)");
    b.real(
        "wedge_apex_below_horizon", [](W& o) -> double& { return o.tracker.apex_below_horizon; }, 0,
        1,
        "with a ground plane: the apex lies at most this fraction of the ground's image height "
        "below its horizon, instead of wedge_max_apex (0: wedge_max_apex always)");
    b.real(
        "wedge_centre_outside", [](W& o) -> double& { return o.tracker.centre_outside; }, 0, 2,
        "the bottom edge's centre lies at most this fraction of the width outside the image");
    b.real(
        "wedge_memory_rate", [](W& o) -> double& { return o.tracker.memory_rate; }, 0, 1,
        "blend rate of the remembered trail appearance");
    b.real(
        "wedge_min_score", [](W& o) -> double& { return o.tracker.min_score; }, 0, 1e6,
        "below this score there is no trail (trail.valid false)");
    b.real(
        "wedge_region_width", [](W& o) -> double& { return o.region.width; }, 0.01, 1,
        "the written region: this central fraction of the wedge's width ...");
    b.real(
        "wedge_region_top", [](W& o) -> double& { return o.region.top; }, 0, 0.99,
        "... below this fraction of the way from apex to bottom");
    return b;
  }();
  return b;
}

class DetectorSwarmNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<ObstacleMask> kObstacles{"obstacles"};
  static constexpr InputPort<GroundEstimate> kGround{"ground"};
  static constexpr InputPort<CameraPose> kPoses{"poses"};
  static constexpr OutputPort<TrailEstimate> kTrail{"trail"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "detector_swarm";
    c.doc =
        "saliency swarm trail detector (Santana et al. 2013) with the 3-D extensions of Silva et "
        "al.";
    c.input(kFrames, "frames to detect the trail in", SyncPolicy::kTrigger);
    c.input(kObstacles, "obstacle mask; absent or stale = the original 2-D detector",
            SyncPolicy::kLatestBefore, false)
        .max_age_ms = 2000;
    c.input(kGround,
            "ground plane: h_max from the camera pitch (paper), the horizon that "
            "bounds the wedge's apex (wedge)",
            SyncPolicy::kLatestBefore, false)
        .max_age_ms = 2000;
    c.input(kPoses, "the depth source's poses; needed with trigger: keyframes", SyncPolicy::kExact,
            false);
    c.output(kTrail, "the neural field, the hypothesis region and its geometry");
    c.param_enum("trigger", "every_frame", {"every_frame", "keyframes"},
                 "run on every frame, or only where the depth source made a keyframe (the paper's "
                 "evaluation)");
    c.param_enum("model", "wedge", {"wedge", "paper"},
                 "wedge: the contrast-wedge tracker (docs/detection.md); paper: the saliency "
                 "swarm of Santana et al. with the 3-D extensions of Silva et al., as at 977c90b");
    c.param_bool("use_3d", true,
                 "use the obstacle mask and ground when present (false: the original detector)");
    binder().declare(&c);
    wedge_binder().declare(&c);
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    keyframes_only_ = p.get_string("trigger") == "keyframes";
    use_3d_ = p.get_bool("use_3d");
    std::string err;
    if (p.get_string("model") == "paper") {
      const SwarmOptions o = binder().apply(p);
      if (!binder().IsValid(o, p, &err)) return Status::Error(err);
      detector_ = std::make_unique<SwarmDetector>(o, ctx.seed());
    } else {
      const W o = wedge_binder().apply(p);
      if (!wedge_binder().IsValid(o, p, &err)) return Status::Error("wedge model: " + err);
      wedge_ = std::make_unique<trail_wedge::WedgeTracker>(o, ctx.seed());
    }
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    if (keyframes_only_) {
      auto pose = in.get(kPoses);
      if (!pose)
        return Status::Error(
            "trigger: keyframes needs the 'poses' input connected to a depth source");
      if (!pose->keyframe) return Status::Ok();
    }
    if (wedge_) return ProcessWedge(*frame, in, out);
    Obstacles3D aid;
    bool have_aid = false;
    int64_t mask_seq = -1;  // which obstacle mask the model was given (frames.jsonl records it)
    if (use_3d_) {
      if (auto m = in.get(kObstacles); m && !m->detector.empty())
        aid.mask = m->detector, have_aid = true, mask_seq = m->data_seq;
      if (auto g = in.get(kGround); g && g->valid) {
        aid.pitch_rad = g->pitch_rad, aid.horizon_row = g->horizon_row, have_aid = true;
      }
    }
    const TrailResult r = detector_->Process(frame->bgr, have_aid ? &aid : nullptr);
    auto t = std::make_shared<TrailEstimate>();
    t->seq = frame->seq, t->t_ns = frame->t_ns;
    t->valid = r.valid, t->field = r.field, t->region = r.region_map, t->image_size = r.image_size;
    t->centroid = r.centroid, t->bbox = r.bbox, t->direction_rad = r.direction_rad,
    t->peak = r.peak;
    t->area_px = r.area_px, t->used_3d = r.used_3d, t->learning = r.learning;
    if (!r.obstacle_mask.empty()) t->used_obstacles = r.obstacle_mask * 255;
    t->obstacles_data_seq = mask_seq;
    out.emit(kTrail, t);
    return Status::Ok();
  }

 private:
  Status ProcessWedge(const Frame& frame, Inputs& in, Outputs& out) {
    cv::Mat mask;
    int64_t mask_seq = -1;  // which obstacle mask the wedge was given (frames.jsonl records it)
    double horizon = trail_wedge::WedgeTracker::kNoHorizon;
    if (use_3d_) {
      if (auto m = in.get(kObstacles); m && !m->detector.empty())
        mask = m->detector, mask_seq = m->data_seq;
      if (auto g = in.get(kGround); g && g->valid) horizon = g->horizon_row;
    }
    const W& o = wedge_->options();
    features_.Compute(frame.bgr, mask, o.features);
    const trail_wedge::WedgeResult r = wedge_->Track(features_, horizon);
    auto t = std::make_shared<TrailEstimate>();
    t->seq = frame.seq, t->t_ns = frame.t_ns;
    t->image_size = frame.bgr.size();
    t->valid = r.valid;
    t->peak = r.score.total;
    const cv::Size work(features_.width(), features_.height());
    t->region = r.valid ? trail_wedge::RasteriseRegion(r.wedge, work, o.region, t->image_size)
                        : cv::Mat::zeros(t->image_size, CV_8U);
    // The field is the region at the detector grid (what the validator thresholds).
    cv::resize(t->region, t->field, kFieldSize, 0, 0, cv::INTER_AREA);
    t->field.convertTo(t->field, CV_32F, 1.0 / 255.0);
    const trail_wedge::RegionGeometry g = trail_wedge::MeasureRegion(t->region);
    t->centroid = g.centroid, t->bbox = g.bbox, t->direction_rad = g.direction_rad;
    t->area_px = g.area_px;
    t->used_3d = features_.has_obstacles();
    t->learning = false;
    if (t->used_3d)
      cv::resize(features_.obstacles() * 255, t->used_obstacles, kFieldSize, 0, 0,
                 cv::INTER_NEAREST);
    t->obstacles_data_seq = mask_seq;
    out.emit(kTrail, t);
    return Status::Ok();
  }

  std::unique_ptr<trail_wedge::WedgeTracker> wedge_;
  trail_wedge::FeatureImage features_;
  std::unique_ptr<SwarmDetector> detector_;
  bool keyframes_only_ = false, use_3d_ = true;
};

}  // namespace
}  // namespace trailscope::detector_swarm

TRAILSCOPE_PLUGIN("detector_swarm", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::detector_swarm::DetectorSwarmNode))
