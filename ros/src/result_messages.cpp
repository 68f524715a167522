#include <trailscope/ros/image_message.h>
#include <trailscope/ros/result_messages.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace trailscope::ros1 {

namespace {

std_msgs::Header Header(int64_t t_ns, const char* frame, int64_t seq) {
  std_msgs::Header h;
  h.stamp = Stamp(t_ns), h.frame_id = frame;
  h.seq = static_cast<uint32_t>(seq);
  return h;
}

geometry_msgs::Quaternion Quaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x(), m.y = q.y(), m.z = q.z(), m.w = q.w();
  return m;
}

diagnostic_msgs::KeyValue Kv(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key, kv.value = value;
  return kv;
}

}  // namespace

::ros::Time Stamp(int64_t t_ns) {
  ::ros::Time t;
  t.fromNSec(static_cast<uint64_t>(std::max<int64_t>(0, t_ns)));
  return t;
}

std::string ExactNumber(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void DeclareResultInputs(NodeContract* c) {
  c->input<trailscope::Frame>("frames", "every frame (triggers one set of messages)",
                              SyncPolicy::kTrigger);
  c->input<TrailEstimate>("trail", "the detector's estimate for the frame", SyncPolicy::kExact,
                          false);
  c->input<Validation>("validation", "the validator's verdict for the frame", SyncPolicy::kExact,
                       false);
  c->input<CameraPose>("poses", "the depth source's pose for the frame", SyncPolicy::kExact, false);
  c->input<Keyframe>("keyframes", "keyframe revisions (their poses place the clouds)",
                     SyncPolicy::kQueue, false)
      .queue_size = 1024;
  c->input<GroundEstimate>("ground", "the latest ground estimate", SyncPolicy::kLatestBefore,
                           false);
  c->input<ObstacleMask>("obstacles", "the latest obstacle mask", SyncPolicy::kLatestBefore, false);
  c->input<PointCloud>("clouds", "labelled keyframe clouds", SyncPolicy::kQueue, false).queue_size =
      1024;
}

geometry_msgs::PolygonStamped TrailRegionMessage(const TrailEstimate& trail, int64_t t_ns) {
  geometry_msgs::PolygonStamped m;
  m.header = Header(t_ns, ResultTopics::kImageFrame, trail.seq);
  cv::Mat region = trail.region_at_image_size();
  if (region.empty()) return m;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  size_t best = 0;  // the largest outline: the hypothesis region is one connected region
  for (size_t i = 1; i < contours.size(); ++i)
    if (cv::contourArea(contours[i]) > cv::contourArea(contours[best])) best = i;
  if (contours.empty()) return m;
  for (const cv::Point& p : contours[best]) {
    geometry_msgs::Point32 q;
    q.x = static_cast<float>(p.x), q.y = static_cast<float>(p.y), q.z = 0;
    m.polygon.points.push_back(q);
  }
  return m;
}

geometry_msgs::PoseStamped TrailDirectionMessage(const TrailEstimate& trail, int64_t t_ns) {
  geometry_msgs::PoseStamped m;
  m.header = Header(t_ns, ResultTopics::kImageFrame, trail.seq);
  m.pose.position.x = trail.centroid.x, m.pose.position.y = trail.centroid.y;
  // direction_rad is measured from image-up (−v) towards +u: the image vector
  // (sin θ, −cos θ). The pose's x axis points along it, rotated about the image's z (into it).
  const double yaw = std::atan2(-std::cos(trail.direction_rad), std::sin(trail.direction_rad));
  m.pose.orientation =
      Quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
  return m;
}

geometry_msgs::PoseStamped GroundPlaneMessage(const GroundEstimate& g, int64_t t_ns) {
  geometry_msgs::PoseStamped m;
  m.header = Header(t_ns, ResultTopics::kCameraFrame, g.seq);
  const Eigen::Vector3d n = g.plane.n.normalized();
  const Eigen::Vector3d foot = -g.plane.d * n;
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n * n.z();  // the optical axis on the plane
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX() - n * n.x();
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x, R.col(1) = n.cross(x), R.col(2) = n;
  m.pose.position.x = foot.x(), m.pose.position.y = foot.y(), m.pose.position.z = foot.z();
  m.pose.orientation = Quaternion(Eigen::Quaterniond(R));
  return m;
}

sensor_msgs::PointCloud2 CloudMessage(const PointCloud& cloud, const Sim3* T, int64_t t_ns) {
  sensor_msgs::PointCloud2 m;
  m.header = Header(t_ns, T ? ResultTopics::kMapFrame : ResultTopics::kCameraFrame, cloud.seq);
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i], f.offset = static_cast<uint32_t>(4 * i);
    f.datatype = sensor_msgs::PointField::FLOAT32, f.count = 1;
    m.fields.push_back(f);
  }
  sensor_msgs::PointField label;
  label.name = "label", label.offset = 12, label.datatype = sensor_msgs::PointField::UINT8;
  label.count = 1;
  m.fields.push_back(label);
  m.height = 1, m.width = static_cast<uint32_t>(cloud.points.size());
  m.is_bigendian = false, m.is_dense = true;
  m.point_step = 16, m.row_step = m.point_step * m.width;
  m.data.assign(static_cast<size_t>(m.row_step), 0);
  const bool labels = cloud.labels.size() == cloud.points.size();
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    Eigen::Vector3f p = cloud.points[i];
    if (T) p = ((*T) * p.cast<double>()).cast<float>();
    std::memcpy(&m.data[16 * i], p.data(), 12);
    m.data[16 * i + 12] = labels ? static_cast<uint8_t>(cloud.labels[i]) : 0;
  }
  return m;
}

ResultMessages::ResultMessages(std::string prefix, double path_period_s)
    : prefix_(std::move(prefix)), path_period_s_(path_period_s) {
  while (!prefix_.empty() && prefix_.back() == '/') prefix_.pop_back();
  path_.header.frame_id = ResultTopics::kMapFrame;
}

std::string ResultMessages::Topic(const char* name) const {
  return name[0] == '/' ? std::string(name) : prefix_ + "/" + name;
}

void ResultMessages::Frame(const Inputs& in, MessageSink* sink) {
  auto frame = in.get<trailscope::Frame>("frames");
  auto trail = in.get<TrailEstimate>("trail");
  auto validation = in.get<Validation>("validation");
  auto pose = in.get<CameraPose>("poses");
  auto ground = in.get<GroundEstimate>("ground");
  auto obstacles = in.get<ObstacleMask>("obstacles");
  const int64_t t = frame->t_ns, seq = frame->seq;
  bool new_keyframe = pose && pose->keyframe;
  for (const auto& kf : in.queue<Keyframe>("keyframes")) {
    if (kf->revision == 0 && kf->seq == seq) new_keyframe = true;
    keyframe_poses_[kf->id] = kf->T_world_cam;
  }
  for (const auto& cloud : in.queue<PointCloud>("clouds")) {
    auto it = keyframe_poses_.find(cloud->keyframe_id);
    sink->Put(
        Topic(ResultTopics::kKeyframeCloud),
        CloudMessage(*cloud, it == keyframe_poses_.end() ? nullptr : &it->second, cloud->t_ns));
  }

  // The masks of sink_run's masks/ files: the hypothesis region and the obstacle mask the detector
  // used, at frame size.
  cv::Mat region = trail ? trail->region_at_image_size() : cv::Mat();
  if (region.empty()) region = cv::Mat::zeros(frame->bgr.size(), CV_8U);
  cv::Mat obst = cv::Mat::zeros(frame->bgr.size(), CV_8U);
  if (trail && !trail->used_obstacles.empty())
    cv::resize(trail->used_obstacles, obst, frame->bgr.size(), 0, 0, cv::INTER_NEAREST);
  else if (!trail && obstacles && !obstacles->full.empty())
    obst = obstacles->full;
  sensor_msgs::Image trail_mask = ImageFromMat(region), obstacle_mask = ImageFromMat(obst);
  trail_mask.header = obstacle_mask.header = Header(t, ResultTopics::kImageFrame, seq);
  sink->Put(Topic(ResultTopics::kTrailMask), trail_mask);
  sink->Put(Topic(ResultTopics::kObstacleMask), obstacle_mask);

  diagnostic_msgs::DiagnosticStatus status;
  status.name = "trailscope", status.hardware_id = "trailscope";
  status.level = diagnostic_msgs::DiagnosticStatus::OK;
  status.values.push_back(Kv("seq", std::to_string(seq)));
  status.values.push_back(Kv("t_ns", std::to_string(t)));
  status.values.push_back(Kv("keyframe", new_keyframe ? "true" : "false"));
  status.values.push_back(Kv("tracking", pose ? to_string(pose->tracking) : "null"));
  std::string message = "seq " + std::to_string(seq);
  if (trail) {
    status.values.push_back(Kv("trail.valid", trail->valid ? "true" : "false"));
    status.values.push_back(Kv("trail.centroid_u", ExactNumber(trail->centroid.x)));
    status.values.push_back(Kv("trail.centroid_v", ExactNumber(trail->centroid.y)));
    status.values.push_back(Kv("trail.direction_rad", ExactNumber(trail->direction_rad)));
    status.values.push_back(Kv("trail.peak", ExactNumber(trail->peak)));
    status.values.push_back(Kv("trail.area_px", ExactNumber(trail->area_px)));
    message += trail->valid ? ": trail" : ": no trail";
    if (trail->valid) {
      sink->Put(Topic(ResultTopics::kTrailRegion), TrailRegionMessage(*trail, t));
      sink->Put(Topic(ResultTopics::kTrailDirection), TrailDirectionMessage(*trail, t));
    }
  }
  if (validation) {
    status.values.push_back(Kv("validation.status", to_string(validation->status)));
    status.values.push_back(Kv("validation.confidence", ExactNumber(validation->confidence)));
    status.values.push_back(
        Kv("validation.conflict_fraction", ExactNumber(validation->conflict_fraction)));
    if (validation->status == ValidationStatus::kCompromised)
      status.level = diagnostic_msgs::DiagnosticStatus::WARN;
    message += std::string(", ") + to_string(validation->status);
  }
  if (ground) {
    status.values.push_back(Kv("ground.valid", ground->valid ? "true" : "false"));
    status.values.push_back(Kv("ground.d", ExactNumber(ground->plane.d)));
    status.values.push_back(Kv("ground.pitch_rad", ExactNumber(ground->pitch_rad)));
    status.values.push_back(Kv("ground.roll_rad", ExactNumber(ground->roll_rad)));
    status.values.push_back(Kv("ground.horizon_row", ExactNumber(ground->horizon_row)));
    status.values.push_back(Kv("ground.age_frames", std::to_string(seq - ground->seq)));
    if (ground->valid) {
      sink->Put(Topic(ResultTopics::kGroundPlane), GroundPlaneMessage(*ground, t));
      geometry_msgs::Vector3Stamped attitude;
      attitude.header = Header(t, ResultTopics::kCameraFrame, seq);
      attitude.vector.x = ground->roll_rad, attitude.vector.y = ground->pitch_rad;
      sink->Put(Topic(ResultTopics::kGroundAttitude), attitude);
    }
  }
  status.message = message;
  diagnostic_msgs::DiagnosticArray array;
  array.header = Header(t, ResultTopics::kCameraFrame, seq);
  array.status.push_back(status);
  sink->Put(Topic(ResultTopics::kStatus), array);

  if (pose && pose->tracking == TrackingState::kOk) {
    const Sim3& T = pose->T_world_cam;
    geometry_msgs::PoseStamped p;
    p.header = Header(t, ResultTopics::kMapFrame, seq);
    p.pose.position.x = T.t.x(), p.pose.position.y = T.t.y(), p.pose.position.z = T.t.z();
    p.pose.orientation = Quaternion(T.q);
    sink->Put(Topic(ResultTopics::kCameraPose), p);
    geometry_msgs::TransformStamped tf;
    tf.header = p.header, tf.child_frame_id = ResultTopics::kCameraFrame;
    tf.transform.translation.x = T.t.x(), tf.transform.translation.y = T.t.y();
    tf.transform.translation.z = T.t.z(), tf.transform.rotation = p.pose.orientation;
    tf2_msgs::TFMessage tfm;
    tfm.transforms.push_back(tf);
    sink->Put(ResultTopics::kTf, tfm);
    path_.poses.push_back(p);
    path_changed_ = true;
  }
  if (path_changed_ && (new_keyframe || t - last_path_t_ns_ >= path_period_s_ * 1e9)) {
    path_.header.stamp = Stamp(t), path_.header.seq = static_cast<uint32_t>(seq);
    sink->Put(Topic(ResultTopics::kCameraPath), path_);
    last_path_t_ns_ = t, path_changed_ = false;
  }
}

void ResultMessages::Finish(MessageSink* sink) {
  if (path_changed_) sink->Put(Topic(ResultTopics::kCameraPath), path_);
  path_changed_ = false;
}

}  // namespace trailscope::ros1
