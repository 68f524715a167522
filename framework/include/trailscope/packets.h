// The packet types of the trailscope graph (architecture.md, "Data on the wire"). Images use OpenCV
// axes: u column, v row, (0, 0) the centre of the top-left pixel. Poses are T_world_cam.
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

struct CameraPose : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.CameraPose/1")
  ~CameraPose() override;
  Sim3 T_world_cam;
  TrackingState tracking = TrackingState::kInitializing;
  bool keyframe = false;  // the depth source made a new keyframe at this frame
  std::string reason;     // why lost / initializing, empty when ok
};

const char* to_string(DepthDensity d);

struct Keyframe : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.Keyframe/1")
  ~Keyframe() override;
  int64_t id = -1;  // keyframe id, unique within a run of one depth source
  int revision =
      0;  // grows as the keyframe's depth keeps improving; ground_ransac keeps the latest
  bool final = false;  // no further revisions will come
  Sim3 T_world_cam;
  DepthDensity density = DepthDensity::kSemiDense;
  cv::Mat bgr;  // the keyframe's image (may be empty for grey-only sources)
  cv::Mat grey;
  cv::Mat idepth;      // CV_32F, inverse depth in map units; NaN = no estimate
  cv::Mat idepth_var;  // CV_32F, variance of idepth; NaN = no estimate
  std::shared_ptr<const CameraModel> camera;
  int points() const;       // number of pixels with an estimate
  double coverage() const;  // points / pixels
};

struct GroundEstimate : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.GroundEstimate/1")
  ~GroundEstimate() override;
  int64_t keyframe_id = -1;
  bool valid = false;
  std::string reason;  // why not valid
  GroundPlane plane;   // n·X + d = 0 in the camera coordinates of this frame, n up, unit
  double pitch_rad = 0, roll_rad = 0;  // conventions.md: β = asin(−n_z), ρ = atan2(n_x, −n_y)
  double horizon_row = 0;              // may lie outside the image
  int inliers = 0;
};

struct ObstacleMask : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.ObstacleMask/1")
  ~ObstacleMask() override;
  cv::Mat full;           // CV_8U at frame size, 255 = obstacle
  cv::Mat graded;         // CV_8U at frame size, brighter = nearer (may be empty)
  cv::Mat detector;       // CV_8U 80x60 (area-reduced), 255 = obstacle
  int64_t data_seq = -1;  // seq of the keyframe whose 3-D data made it; age = seq - data_seq frames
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

struct TrailEstimate : Packet {
  TRAILSCOPE_PACKET_TYPE("trailscope.TrailEstimate/1")
  ~TrailEstimate() override;
  bool valid = false;        // a hypothesis exists and its peak is above the node's min_peak
  cv::Mat field;             // CV_32F 80x60, the neural field
  cv::Mat region;            // CV_8U, 255 inside the hypothesis region: detector_swarm 80x60,
                             // detector_brightband image size (region_at_image_size() for masks)
  cv::Size image_size;       // frame size that the image-space fields below refer to
  cv::Point2d centroid;      // image pixels
  cv::Rect2d bbox;           // image pixels, [x, y, w, h]
  double direction_rad = 0;  // principal axis from image-up (−v) towards +u, in (−π/2, π/2]
  double peak = 0;           // field value at the hypothesis maximum
  double area_px = 0;        // region area in image pixels
  bool used_3d = false;      // an obstacle mask modulated this estimate
  bool learning = false;     // still in the learning phase
  cv::Mat used_obstacles;    // CV_8U 80x60 mask the detector used (empty when none)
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
