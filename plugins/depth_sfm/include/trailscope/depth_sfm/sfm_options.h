// Every number of the sparse SfM core, one Options struct per stage (Ceres style): a default and a
// comment saying what it does and where the value comes from. Aggregated in SfmOptions.
#pragma once

#include <string>

namespace trailscope::depth_sfm {

// FAST corners, tracked frame to frame by pyramidal Lucas-Kanade (KLT), detected in a grid of
// buckets so they spread over the image. Chosen over ORB on measurement: KLT gives sub-pixel
// correspondences at a fraction of ORB's cost (docs/notes/2026-12-13-depth-sfm-features.md);
// ORB's advantage (re-detection after loss, relocalisation) is not used by this core, which
// re-initialises instead.
struct FeatureOptions {
  int max_features = 300;         // target number of live tracks after replenishing at a keyframe
  int grid_cols = 8;              // bucketing grid: each cell holds at most
  int grid_rows = 6;              //   ceil(max_features / cells) features
  int fast_threshold = 20;        // FAST intensity threshold (ORB-SLAM's iniThFAST = 20)
  int fast_min_threshold = 7;     // retried in cells where the first pass found nothing
                                  // (ORB-SLAM's minThFAST = 7), for low-contrast regions
  double min_distance_px = 12.0;  // no new corner closer than this to any live track
  int border_px = 12;             // corners closer to the border are ignored (KLT window fits)
  int klt_window_px = 21;         // KLT window side (OpenCV's default 21)
  int klt_pyramid_levels = 3;     // highest pyramid level (0 = no pyramid); 3 covers ~8x window
  int klt_max_iterations = 30;    // KLT iterations per level (OpenCV default 30)
  double klt_epsilon = 0.01;      // KLT stop when the update is below this (px, OpenCV default)
  double klt_min_eigen = 1e-4;    // OpenCV's minEigThreshold: rejects textureless windows
  bool forward_backward_check = true;    // track back and reject tracks that do not return
  double max_forward_backward_px = 1.0;  // forward-backward error above this rejects a track

  bool IsValid(std::string* error) const;
};

enum class RelativePoseAlgorithm { kNister, kStewenius };  // OpenGV's central 5-point solvers
enum class AbsolutePoseAlgorithm { kKneip, kEpnp };        // OpenGV's Kneip P3P or EPnP

// Two-view initialisation: 5-point relative pose in OpenGV's RANSAC, then triangulation.
struct InitOptions {
  RelativePoseAlgorithm algorithm = RelativePoseAlgorithm::kNister;
  int min_tracks = 60;  // fewer live tracks from the reference: restart from this frame
  double min_median_flow_px = 12.0;  // attempt only once the median track moved this far
  double ransac_threshold_px = 1.0;  // inlier threshold, converted to OpenGV's 1 - cos(angle)
  int ransac_max_iterations = 300;   // upper bound; OpenGV stops earlier by its probability rule
  double ransac_probability = 0.999;
  double min_inlier_ratio = 0.7;  // fewer RANSAC inliers / tracks: motion model does not explain
                                  // the scene (e.g. independent motion) - keep waiting
  int min_points = 50;            // triangulated points needed to accept the map
  double min_median_parallax_deg = 1.0;  // median ray angle of the triangulated points: below it
                                         // the baseline is too short / motion is a rotation
                                         // (ORB-SLAM requires 1 deg for its initialisation)
  int max_frames = 60;                   // frames after which a reference that never initialised is
                                         // replaced by the current frame

  bool IsValid(std::string* error) const;
};

// Triangulation checks for new map points (two-view init and mapping).
struct TriangulationOptions {
  double max_reprojection_error_px = 2.0;  // in every view used
  double min_parallax_deg = 1.0;  // ray angle below this: depth too uncertain, wait for more
                                  // baseline (mapping; the init uses its own median test)
  double min_depth = 1e-6;        // cheirality: camera-frame z must exceed this (map units)

  bool IsValid(std::string* error) const;
};

// Tracking every frame: absolute pose RANSAC on tracked map points, then Gauss-Newton.
struct TrackingOptions {
  AbsolutePoseAlgorithm algorithm = AbsolutePoseAlgorithm::kKneip;
  double ransac_threshold_px = 2.0;  // inlier threshold, as an angle for OpenGV
  int ransac_max_iterations = 100;
  double ransac_probability = 0.99;
  int refine_iterations = 10;    // motion-only Gauss-Newton iterations (stops early on converge)
  double huber_delta_px = 2.45;  // Huber on reprojection: sqrt(5.991), the 95% chi2 bound for
                                 // 2 dof at 1 px noise (ORB-SLAM's motion-only BA)
  double inlier_threshold_px = 2.45;  // reprojection error after refinement; outliers above it
  int min_inliers = 25;               // fewer inliers: the frame is "lost"
  double min_inlier_ratio = 0.4;      // inliers / tracked map points below this: "lost"
  int max_outlier_frames = 3;         // a track that is a pose outlier this many frames in a row is
                                      // detached from its map point and dropped
  bool constant_velocity_prediction = true;  // seed KLT of mapped tracks with the constant-velocity
                                             // predicted projection (helps fast motion)

  bool IsValid(std::string* error) const;
};

// When a tracked frame becomes a keyframe.
struct KeyframeOptions {
  double min_parallax_deg = 1.5;   // median rotation-compensated ray angle between the last
                                   // keyframe and this frame over their shared tracks
  double min_tracked_ratio = 0.6;  // tracked map points / those at the last keyframe below this
  int min_tracked_points = 80;     // or tracked map points below this: make a keyframe (track
                                   // loss) so new features are detected before tracking fails
  int min_frames_between = 2;      // never two keyframes closer than this (frames)
  int max_frames_between = 30;     // always a keyframe after this many frames (0 = off)

  bool IsValid(std::string* error) const;
};

// Local bundle adjustment (Ceres) of the recent keyframes and the points they see.
struct BundleOptions {
  int window_keyframes = 6;      // newest keyframes optimised; keyframes outside the window that
                                 // see the window's points are held fixed (ORB-SLAM local BA)
  double huber_delta_px = 2.45;  // robust loss: Huber, sqrt(5.991) px (ORB-SLAM)
  int max_iterations = 10;       // Levenberg-Marquardt iterations per keyframe
  double function_tolerance = 1e-6;   // Ceres' relative cost change stop
  double outlier_threshold_px = 3.0;  // observations with a larger error after BA are removed
  double pixel_noise_px = 1.0;        // sigma of a feature position: scales the point covariance
  double revision_min_relative_change = 0.01;   // a window keyframe gets a new revision when a
                                                // point's inverse depth or the pose changed more
                                                // than this (relative to the median inverse depth;
                                                // 1%: below the depth noise ground_ransac sees,
                                                // and each revision costs two image-sized floats)
  double revision_min_changed_fraction = 0.05;  // ... and when more than this fraction of its
                                                // points moved (as above), appeared or vanished

  bool IsValid(std::string* error) const;
};

// Map maintenance.
struct MapOptions {
  int min_observations = 2;          // keyframes that must see a point; fewer after culling: erased
  int reinit_after_lost_frames = 3;  // consecutive lost frames after which the map is dropped and
                                     // a new two-view initialisation starts

  bool IsValid(std::string* error) const;
};

struct SfmOptions {
  FeatureOptions features;
  InitOptions init;
  TriangulationOptions triangulation;
  TrackingOptions tracking;
  KeyframeOptions keyframes;
  BundleOptions bundle;
  MapOptions map;

  bool IsValid(std::string* error) const;
};

}  // namespace trailscope::depth_sfm
