// sink_rosbag through `trailscope run --bag`: the results bag, read back with the rosbag API,
// says what frames.jsonl and the mask files of the same run say, on the documented topics.
#include <geometry_msgs/PolygonStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <trailscope/records/frames_jsonl.h>
#include <trailscope/records/time_text.h>
#include <trailscope/records/tum_trajectory.h>
#include <trailscope/ros/image_message.h>
#include <trailscope/ros/result_messages.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "ros_test_util.h"

using namespace trailscope;
using namespace trailscope::rostest;

namespace {

std::map<std::string, std::string> Values(const diagnostic_msgs::DiagnosticArray& a) {
  std::map<std::string, std::string> v;
  for (const auto& kv : a.status.at(0).values) v[kv.key] = kv.value;
  return v;
}

cv::Mat MaskOf(const sensor_msgs::Image& msg) {
  cv::Mat bgr, grey;
  std::string why;
  EXPECT_TRUE(ros1::DecodeImage(msg, &bgr, &why)) << why;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

TEST(BagOutput, ResultsBagMatchesFramesJsonlAndMasks) {
  const std::string sequence = CachedSequence("straight", 24, 320, 240);
  const std::string dir = WorkDir("bag_output");
  const std::string bag_path = dir + "/results.bag";
  // The oracle graph: ground planes, obstacle masks and labelled clouds from the first keyframe.
  const Output o = Trailscope(
      "run " + std::string(TRAILSCOPE_SOURCE_DIR) + "/configs/oracle.yaml --input " + sequence +
      " --output " + dir + "/run --quiet --save-masks --set out.overlay=false --bag " + bag_path);
  ASSERT_EQ(o.code, 0) << o.text;
  const auto frames = records::ReadFramesJsonl(dir + "/run/frames.jsonl");
  ASSERT_EQ(frames.size(), 24u);

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, std::vector<rosbag::MessageInstance>> by_topic;
  rosbag::View view(bag);
  for (const rosbag::MessageInstance& m : view) by_topic[m.getTopic()].push_back(m);
  std::map<int64_t, const records::FrameRecord*> by_t;
  for (const auto& f : frames) by_t[f.t_ns] = &f;
  auto frame_at = [&](const ::ros::Time& stamp) -> const records::FrameRecord& {
    auto it = by_t.find(static_cast<int64_t>(stamp.toNSec()));
    EXPECT_NE(it, by_t.end()) << "no frame at " << stamp.toNSec();
    return *it->second;
  };

  // status: one per frame, with frames.jsonl's values.
  const auto& status = by_topic["/trailscope/status"];
  ASSERT_EQ(status.size(), frames.size());
  int valid_trails = 0, valid_grounds = 0, poses = 0, compromised = 0;
  for (const auto& m : status) {
    auto a = m.instantiate<diagnostic_msgs::DiagnosticArray>();
    ASSERT_TRUE(a);
    const records::FrameRecord& f = frame_at(a->header.stamp);
    auto v = Values(*a);
    EXPECT_EQ(v["seq"], std::to_string(f.seq));
    EXPECT_EQ(v["keyframe"], f.keyframe ? "true" : "false");
    ASSERT_TRUE(f.trail && f.validation && f.ground);
    EXPECT_EQ(v["trail.valid"], f.trail->valid ? "true" : "false");
    EXPECT_EQ(std::stod(v["trail.centroid_u"]), f.trail->centroid[0]);
    EXPECT_EQ(std::stod(v["trail.centroid_v"]), f.trail->centroid[1]);
    EXPECT_EQ(std::stod(v["trail.direction_rad"]), f.trail->direction_rad);
    EXPECT_EQ(std::stod(v["trail.area_px"]), f.trail->area_px);
    EXPECT_EQ(v["validation.status"], ToString(f.validation->status));
    EXPECT_EQ(std::stod(v["validation.confidence"]), f.validation->confidence);
    EXPECT_EQ(v["ground.valid"], f.ground->valid ? "true" : "false");
    EXPECT_EQ(std::stod(v["ground.d"]), f.ground->plane.d);
    EXPECT_EQ(std::stoll(v["ground.age_frames"]), f.ground->age_frames);
    valid_trails += f.trail->valid, valid_grounds += f.ground->valid, poses += f.pose.has_value();
    compromised += f.validation->status == ValidationStatus::kCompromised;
    EXPECT_EQ(a->status.at(0).level, f.validation->status == ValidationStatus::kCompromised
                                         ? diagnostic_msgs::DiagnosticStatus::WARN
                                         : diagnostic_msgs::DiagnosticStatus::OK);
  }
  EXPECT_GT(valid_trails, 10);
  EXPECT_GT(valid_grounds, 10);
  EXPECT_EQ(poses, 24);

  // The trail: region and direction for every frame with a valid hypothesis.
  ASSERT_EQ(by_topic["/trailscope/trail/direction"].size(), static_cast<size_t>(valid_trails));
  ASSERT_EQ(by_topic["/trailscope/trail/region"].size(), static_cast<size_t>(valid_trails));
  for (const auto& m : by_topic["/trailscope/trail/direction"]) {
    auto p = m.instantiate<geometry_msgs::PoseStamped>();
    const records::FrameRecord& f = frame_at(p->header.stamp);
    EXPECT_TRUE(f.trail->valid);
    EXPECT_EQ(p->pose.position.x, f.trail->centroid[0]);
    EXPECT_EQ(p->pose.position.y, f.trail->centroid[1]);
    const Eigen::Quaterniond q(p->pose.orientation.w, p->pose.orientation.x, p->pose.orientation.y,
                               p->pose.orientation.z);
    const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();  // along (sin θ, −cos θ) in the image
    EXPECT_NEAR(std::atan2(x.x(), -x.y()), f.trail->direction_rad, 1e-9);
  }
  for (const auto& m : by_topic["/trailscope/trail/region"]) {
    auto poly = m.instantiate<geometry_msgs::PolygonStamped>();
    const records::FrameRecord& f = frame_at(poly->header.stamp);
    ASSERT_GE(poly->polygon.points.size(), 3u);
    const auto& b = f.trail->bbox;  // the outline lies on the hypothesis region's box
    for (const auto& pt : poly->polygon.points) {
      EXPECT_GE(pt.x, b[0] - 1);
      EXPECT_LE(pt.x, b[0] + b[2]);
      EXPECT_GE(pt.y, b[1] - 1);
      EXPECT_LE(pt.y, b[1] + b[3]);
    }
  }

  // Masks: the run's mask files, pixel for pixel.
  for (const char* kind : {"trail", "obstacles"}) {
    const auto& masks =
        by_topic[std::string("/trailscope/") + (kind[0] == 't' ? "trail/mask" : "obstacles/mask")];
    ASSERT_EQ(masks.size(), frames.size()) << kind;
    for (const auto& m : masks) {
      auto img = m.instantiate<sensor_msgs::Image>();
      EXPECT_EQ(img->encoding, "mono8");
      const records::FrameRecord& f = frame_at(img->header.stamp);
      char name[64];
      std::snprintf(name, sizeof name, "/run/masks/%06lld_%s.png", static_cast<long long>(f.seq),
                    kind);
      const cv::Mat file = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(file.empty()) << name;
      EXPECT_EQ(cv::norm(MaskOf(*img), file, cv::NORM_INF), 0) << name;
    }
  }

  // The camera: pose and tf per tracked frame, the path of them all at the end.
  ASSERT_EQ(by_topic["/trailscope/camera/pose"].size(), static_cast<size_t>(poses));
  ASSERT_EQ(by_topic["/tf"].size(), static_cast<size_t>(poses));
  for (const auto& m : by_topic["/trailscope/camera/pose"]) {
    auto p = m.instantiate<geometry_msgs::PoseStamped>();
    const records::FrameRecord& f = frame_at(p->header.stamp);
    ASSERT_TRUE(f.pose);
    EXPECT_EQ(p->header.frame_id, "trailscope_map");
    EXPECT_EQ(p->pose.position.x, f.pose->t.x());
    EXPECT_EQ(p->pose.position.z, f.pose->t.z());
    EXPECT_EQ(p->pose.orientation.w, f.pose->q.w());
  }
  const auto& paths = by_topic["/trailscope/camera/path"];
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.back().instantiate<nav_msgs::Path>()->poses.size(), static_cast<size_t>(poses));

  // The ground: the plane as a pose (origin −d·n, z axis n) and the attitude, per valid estimate.
  ASSERT_EQ(by_topic["/trailscope/ground/plane"].size(), static_cast<size_t>(valid_grounds));
  ASSERT_EQ(by_topic["/trailscope/ground/attitude"].size(), static_cast<size_t>(valid_grounds));
  for (const auto& m : by_topic["/trailscope/ground/plane"]) {
    auto p = m.instantiate<geometry_msgs::PoseStamped>();
    const records::FrameRecord& f = frame_at(p->header.stamp);
    const Eigen::Vector3d o(p->pose.position.x, p->pose.position.y, p->pose.position.z);
    const Eigen::Quaterniond q(p->pose.orientation.w, p->pose.orientation.x, p->pose.orientation.y,
                               p->pose.orientation.z);
    EXPECT_NEAR((q * Eigen::Vector3d::UnitZ() - f.ground->plane.n).norm(), 0, 1e-9);
    EXPECT_NEAR((o + f.ground->plane.d * f.ground->plane.n).norm(), 0, 1e-9);
  }
  for (const auto& m : by_topic["/trailscope/ground/attitude"]) {
    auto a = m.instantiate<geometry_msgs::Vector3Stamped>();
    const records::FrameRecord& f = frame_at(a->header.stamp);
    EXPECT_EQ(a->vector.x, f.ground->roll_rad);
    EXPECT_EQ(a->vector.y, f.ground->pitch_rad);
  }

  // Keyframe clouds: x y z float32 and a label field with ground and obstacle points.
  const auto& clouds = by_topic["/trailscope/keyframes/cloud"];
  ASSERT_FALSE(clouds.empty());
  int labels[4] = {0, 0, 0, 0};
  for (const auto& m : clouds) {
    auto c = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_EQ(c->fields.size(), 4u);
    EXPECT_EQ(c->fields[3].name, "label");
    EXPECT_EQ(c->header.frame_id, "trailscope_map");
    ASSERT_EQ(c->data.size(), static_cast<size_t>(c->point_step) * c->width);
    for (uint32_t i = 0; i < c->width; ++i) {
      const uint8_t l = c->data[i * c->point_step + 12];
      ASSERT_LT(l, 4);
      ++labels[l];
      float xyz[3];
      std::memcpy(xyz, &c->data[i * c->point_step], 12);
      ASSERT_TRUE(std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]));
    }
  }
  EXPECT_GT(labels[1], 100);  // ground
  EXPECT_GT(labels[2], 0);    // obstacles
}

// Issue 22: a bag stamped in Unix time with odd nanoseconds (as a real camera driver stamps) keeps
// every nanosecond through the run: frames.jsonl, trajectory.txt and the results bag's headers all
// carry the input's stamps exactly (the oracle reads its ground truth from the sequence folder).
TEST(BagOutput, UnixEpochStampsReachEveryOutputExactly) {
  const std::string sequence = CachedSequence("straight", 12, 160, 120);
  const std::string dir = WorkDir("bag_output_unix_time");
  BagSpec spec;
  std::vector<int64_t> stamps;
  spec.stamp = [&stamps](int i, int64_t t) {
    const int64_t s = 1403715274312143104LL + t + (i * 7919) % 1000;
    stamps.push_back(s);
    return s;
  };
  WriteBag(sequence, dir + "/flight.bag", spec);
  ASSERT_EQ(stamps.size(), 12u);
  const Output o =
      Trailscope("run " + std::string(TRAILSCOPE_SOURCE_DIR) + "/configs/oracle.yaml --input " +
                 dir + "/flight.bag --output " + dir +
                 "/run --quiet --set out.overlay=false --set depth.ground_truth=" + sequence +
                 " --bag " + dir + "/results.bag");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::set<int64_t> in(stamps.begin(), stamps.end());
  const auto frames = records::ReadFramesJsonl(dir + "/run/frames.jsonl");
  ASSERT_EQ(frames.size(), stamps.size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].t_ns, stamps[i]);
  const records::Trajectory traj = records::ReadTumTrajectory(dir + "/run/trajectory.txt");
  ASSERT_EQ(traj.size(), stamps.size());
  for (size_t i = 0; i < traj.size(); ++i) EXPECT_EQ(traj[i].t_ns, stamps[i]);
  EXPECT_NE(ReadFile(dir + "/run/trajectory.txt").find(records::FormatSeconds(stamps[5]) + " "),
            std::string::npos);

  rosbag::Bag bag(dir + "/results.bag", rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::set<int64_t> status, poses;
  for (const rosbag::MessageInstance& m : view) {
    if (auto a = m.instantiate<diagnostic_msgs::DiagnosticArray>())
      status.insert(static_cast<int64_t>(a->header.stamp.toNSec()));
    if (auto p = m.instantiate<geometry_msgs::PoseStamped>();
        p && m.getTopic() == "/trailscope/camera/pose")
      poses.insert(static_cast<int64_t>(p->header.stamp.toNSec()));
  }
  EXPECT_EQ(status, in);
  EXPECT_EQ(poses, in);
}

TEST(BagOutput, BagFlagWithoutASinkRunIsAUsageError) {
  const std::string dir = WorkDir("bag_output_no_sink");
  std::ofstream(dir + "/g.yaml")
      << "trailscope: 1\nnodes:\n  - id: video\n    plugin: source_video\n"
         "  - id: d\n    plugin: detector_swarm\n    inputs: { frames: "
         "video/frames }\n";
  const Output o = Trailscope("validate " + dir + "/g.yaml --bag " + dir + "/x.bag");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("--bag " + dir + "/x.bag: the graph has no sink_run node"),
            std::string::npos)
      << o.text;
}

}  // namespace
