// The packet types of the graph (docs/architecture.md, "Data on the wire"). Images use OpenCV
// axes: u column, v row, (0, 0) the centre of the top-left pixel. Poses are T_world_cam.
//
// Role contracts (docs/roles.md: "Writing a depth source / a detector / a ground stage"): beside
// each field, who reads it and what is mandatory. `trailscope run --check-packets`, the node
// harness and every test run hold each emitted packet to the mandatory rules (host/packet_check.h).
// Every packet: seq >= 0, the frame it describes (emit from process() stamps the trigger's when
// unset).
#pragma once

#include <trailscope/camera.h>
#include <trailscope/packet.h>
#include <trailscope/pose.h>
#include <trailscope/types/depth_density.h>
#include <trailscope/types/ground_plane.h>
#include <trailscope/types/point_label.h>
#include <trailscope/types/tracking_state.h>
#include <trailscope/types/validation_status.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace trailscope {

struct Frame : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.Frame/1")
  ~Frame() override;
  cv::Mat bgr;   // CV_8UC3
  cv::Mat grey;  // CV_8UC1
  std::shared_ptr<const CameraModel>
      camera;  // of this image as emitted (after any resize/undistortion)
};

// TrackingState, DepthDensity, PointLabel and ValidationStatus are the house vocabulary
// (trailscope/types/). to_string() is the SDK's spelling of their ToString().
const char* to_string(TrackingState s);

// A depth source's `poses`: mandatory on EVERY frame, tracked or not (ground_ransac takes them with
// sync: exact; a frame without its pose gets no re-projected ground or obstacles).
struct CameraPose : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.CameraPose/1")
  ~CameraPose() override;
  // World <- this frame's camera. When tracking is ok: finite, unit q, s > 0 (ground_ransac
  // re-projects with it; sink_run writes trajectory.txt).
  Sim3 T_world_cam;
  // ok only when T_world_cam is an estimate (ground_ransac, sink_run, eval's tracking loss).
  TrackingState tracking = TrackingState::kInitializing;
  bool keyframe = false;  // a new keyframe at this frame (detector_swarm with trigger: keyframes)
  std::string reason;     // why lost / initializing (should be set then), empty when ok
};

const char* to_string(DepthDensity d);

// A depth source's `keyframes`: each keyframe when made (revision 0) and again as its depth
// improves (same id, revision + 1), the last with final. Read by ground_ransac and sink_run.
struct Keyframe : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.Keyframe/1")
  ~Keyframe() override;
  int64_t id = -1;  // >= 0, unique within the run, increasing with time
  // >= 0; never goes down for one id, none after the final one. ground_ransac keeps the newest and
  // segments new, final and every segment_every_revisions-th revision.
  int revision = 0;
  bool final = false;  // no further revisions will come
  // World <- keyframe camera, the same world and scale as the poses; finite, unit q, s > 0.
  // ground_ransac accumulates the last keyframes_in_union keyframes in the world with it.
  Sim3 T_world_cam;
  // dense only when missing depth means nothing in range (ground_ransac may then clear obstacle
  // footprints there); semi_dense gets ground_ransac's neighbour-support test.
  DepthDensity density = DepthDensity::kSemiDense;
  cv::Mat bgr;   // optional: CV_8UC3 of idepth's size, the keyframe's image
  cv::Mat grey;  // optional: CV_8UC1 of idepth's size
  // Mandatory: CV_32FC1 at exactly the camera's width x height; 1/z along the optical axis in
  // 1/map units (any scale for a monocular map); NaN (or <= 0, or inf) = no estimate.
  cv::Mat idepth;
  // Optional: empty (unknown, every estimate accepted) or CV_32FC1 of idepth's size, the variance
  // of idepth in (1/map units)^2; NaN or < 0 rejects that pixel (ground_ransac's variance test).
  cv::Mat idepth_var;
  // Mandatory and valid: the intrinsics of idepth's image (scale the frame's camera when working
  // at another size). A keyframe without one gets ground_ransac's valid: false with the reason.
  std::shared_ptr<const CameraModel> camera;
  int points() const;       // number of pixels with an estimate
  double coverage() const;  // points / pixels
};

// A ground stage's `ground`: at least one for every keyframe it processes (valid or not), and
// on the frames it carries a plane to. Read by detector_swarm, validator, controller_trail and
// sink_run; when valid is false only `reason` means anything.
struct GroundEstimate : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.GroundEstimate/1")
  ~GroundEstimate() override;
  int64_t keyframe_id = -1;  // the keyframe whose data made it
  bool valid = false;
  std::string reason;  // mandatory when not valid: why (sink_run writes it to frames.jsonl)
  // n·X + d = 0 in the camera coordinates of this frame, n up and unit, d in map units; finite
  // when valid (controller_trail's pitch, eval's normal error).
  GroundPlane plane;
  // docs/conventions.md: β = asin(−n_z), ρ = atan2(n_x, −n_y); finite when valid
  // (detector_swarm's h_max from the pitch).
  double pitch_rad = 0, roll_rad = 0;
  // A row of this frame (may lie outside the image; NaN: undefined): detector_swarm and validator
  // search below it.
  double horizon_row = 0;
  int inliers = 0;
};

// A ground stage's `obstacles`.
struct ObstacleMask : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.ObstacleMask/1")
  ~ObstacleMask() override;
  cv::Mat full;    // empty or CV_8UC1 at frame size, 255 = obstacle (sink_run's masks, eval's IoU)
  cv::Mat graded;  // empty or CV_8UC1 of full's size, brighter = nearer
  cv::Mat detector;  // empty or CV_8UC1 80x60 (area-reduced), 255 = obstacle: what detector_swarm
                     // and validator read
  // seq of the keyframe whose 3-D data made it, <= seq; age = seq - data_seq frames (validator)
  int64_t data_seq = -1;
  int64_t data_t_ns = 0;
  bool reprojected = false;  // carried to this frame with the tracked pose (not a keyframe mask)
};

struct PointCloud : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.PointCloud/1")
  ~PointCloud() override;
  int64_t keyframe_id = -1;
  int revision = 0;
  std::vector<Eigen::Vector3f> points;  // camera coordinates of that keyframe
  std::vector<PointLabel> labels;       // same size as points (or empty)
  std::vector<cv::Vec3b> colours;       // BGR, same size as points (or empty)
};

// A detector's `trail`, on every frame it runs on (valid: false when it has no hypothesis). Read by
// validator, controller_trail, sink_run and eval.
struct TrailEstimate : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.TrailEstimate/1")
  ~TrailEstimate() override;
  bool valid = false;    // a hypothesis exists and its peak is above the node's min_peak
  cv::Mat field;         // empty or CV_32F 80x60, the neural field (validator: empty = nothing to
                         // validate)
  cv::Mat region;        // CV_8U, 255 inside the hypothesis region, non-empty when valid:
                         // detector_swarm 80x60, detector_brightband image size
                         // (region_at_image_size() for masks and eval's trail success)
  cv::Size image_size;   // frame size that the image-space fields below refer to; > 0 when valid
  cv::Point2d centroid;  // image pixels; finite when valid (controller_trail steers to it)
  cv::Rect2d bbox;       // image pixels, [x, y, w, h]; finite when valid
  double direction_rad = 0;  // principal axis from image-up (−v) towards +u, in (−π/2, π/2]
  double peak = 0;           // field value at the hypothesis maximum
  double area_px = 0;        // region area in image pixels
  bool used_3d = false;      // an obstacle mask modulated this estimate
  bool learning = false;     // still in the learning phase
  cv::Mat used_obstacles;    // CV_8U 80x60 mask the detector used (empty when none)
  // data_seq of the ObstacleMask the detector was given for this estimate (the seq of the keyframe
  // whose 3-D data made it), -1 when it had none. In --realtime the sink's own `obstacles` input
  // may hold a newer mask than the detector's, so frames.jsonl records this one (ABI 3.0).
  int64_t obstacles_data_seq = -1;
  cv::Mat region_at_image_size() const;  // region upsampled (nearest) to image_size
};

const char* to_string(ValidationStatus s);

struct Validation : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.Validation/1")
  ~Validation() override;
  ValidationStatus status = ValidationStatus::kNo3d;
  double confidence = 0;
  double conflict_fraction = 0;
  std::vector<cv::Rect> conflicts;  // in 80x60 detector coordinates
  cv::Size grid_size{80, 60};
};

// Closed-loop flights (issue 21). The drone's commands for the next frame period, in its
// forward-left-up body frame (controller_trail -> source_trailsim_live, through a back edge).
struct DroneCommand : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.DroneCommand/1")
  ~DroneCommand() override;
  double forward_mps = 0;   // forward speed
  double lateral_mps = 0;   // sideways speed, positive to the left
  double yaw_rate_rps = 0;  // positive: turning left (counter-clockwise seen from above)
  std::string mode;         // why: "trail", "compromised", "no_trail", "straight"
};

// A depth image: depth along the optical axis in metres (CV_32F), 0 = no surface. Ground truth of
// a simulated camera (gt_depth ports).
struct DepthImage : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.DepthImage/1")
  ~DepthImage() override;
  cv::Mat depth_m;
};

// Where a simulated flight stands at a frame (gt_flight): ground truth, for its scorer only.
struct FlightState : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.FlightState/1")
  ~FlightState() override;
  double t_s = 0;                                             // simulated time of the frame
  double x_m = 0, y_m = 0, z_m = 0;                           // camera centre, world (z up)
  double yaw_rad = 0;                                         // heading of the drone's body
  double forward_mps = 0, lateral_mps = 0, yaw_rate_rps = 0;  // its response so far
  double distance_m = 0;       // along the main trail's centre line since the start
  double offset_m = 0;         // from the main trail's centre line
  double half_width_m = 0;     // of the trail there
  double clearance_m = 0;      // to the nearest object surface
  double mean_offset_m = 0;    // over the flight so far
  double length_m = 0;         // the world's flight length
  int64_t commands = 0;        // commands received so far
  int64_t skipped = 0;         // simulated realtime: camera frames not taken so far
  double mean_latency_ms = 0;  // simulated realtime: mean delay of a command so far
  std::string end_reason;      // empty while flying; else left_trail, collision,
                               // end_of_world or timeout
};

}  // namespace trailscope
