// The invariants of `--check-packets` (packet_check.h). Each rule is one a consumer in the tree
// relies on (packets.h names the consumer beside the field); a rule no consumer needs is not here.
#include <trailscope/host/packet_check.h>
#include <trailscope/packets.h>

#include <cmath>
#include <opencv2/core.hpp>

namespace trailscope::host {
namespace {

// The detector grid of ObstacleMask::detector and TrailEstimate::field (conventions.md).
const cv::Size kDetectorGrid{80, 60};
// How far from 1 a unit quaternion or a unit normal may be: float rounding of a normalised vector,
// well below any error a consumer would notice.
constexpr double kUnitTolerance = 1e-3;

std::string SizeText(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}
std::string SizeText(const cv::Mat& m) { return SizeText(m.size()); }

std::string TypeText(int type) {
  switch (type) {
    case CV_8UC1:
      return "CV_8UC1";
    case CV_8UC3:
      return "CV_8UC3";
    case CV_32FC1:
      return "CV_32FC1";
    default:
      return "OpenCV type " + std::to_string(type);
  }
}

// "" when `m` is empty (and may be) or of `type`; the problem otherwise.
std::string ImageProblem(const char* name, const cv::Mat& m, int type, bool may_be_empty) {
  if (m.empty()) return may_be_empty ? "" : std::string(name) + " is empty";
  if (m.type() != type)
    return std::string(name) + " is " + TypeText(m.type()) + ", not " + TypeText(type);
  return "";
}

std::string PoseProblem(const char* name, const Sim3& T) {
  const bool finite = std::isfinite(T.q.norm()) && T.t.allFinite() && std::isfinite(T.s);
  if (!finite) return std::string(name) + " is not finite";
  if (std::abs(T.q.norm() - 1) > kUnitTolerance)
    return std::string(name) + ".q is not a unit quaternion (norm " + std::to_string(T.q.norm()) +
           ")";
  if (!(T.s > 0)) return std::string(name) + ".s must be > 0, got " + std::to_string(T.s);
  return "";
}

std::string CheckFrame(const Frame& f) {
  if (auto p = ImageProblem("bgr", f.bgr, CV_8UC3, false); !p.empty()) return p;
  if (auto p = ImageProblem("grey", f.grey, CV_8UC1, false); !p.empty()) return p;
  if (f.grey.size() != f.bgr.size())
    return "grey is " + SizeText(f.grey) + " but bgr is " + SizeText(f.bgr) + " (one image)";
  // A frame may come without a camera (a 2-D graph needs none; a depth source that needs one says
  // so itself), but one it carries is the image's.
  if (f.camera && (f.camera->width != f.bgr.cols || f.camera->height != f.bgr.rows))
    return "camera is " + SizeText(cv::Size(f.camera->width, f.camera->height)) +
           " but the image is " + SizeText(f.bgr) + " (the camera of the image as emitted)";
  return "";
}

std::string CheckPose(const CameraPose& p) {
  // Only a tracked pose is used as a pose (ground_ransac's re-projection, the trajectory).
  if (p.tracking == TrackingState::kOk) return PoseProblem("T_world_cam", p.T_world_cam);
  return "";
}

std::string CheckKeyframe(const Keyframe& k) {
  if (k.id < 0) return "id is " + std::to_string(k.id) + " (must be >= 0)";
  if (k.revision < 0) return "revision is " + std::to_string(k.revision) + " (must be >= 0)";
  if (!k.camera) return "camera is null (ground_ransac back-projects idepth with it)";
  if (std::string why; !k.camera->pinhole().IsValid(&why)) return "camera: " + why;
  if (auto p = ImageProblem("idepth", k.idepth, CV_32FC1, false); !p.empty()) return p;
  const cv::Size cam(k.camera->width, k.camera->height);
  if (k.idepth.size() != cam)
    return "idepth is " + SizeText(k.idepth) + " but its camera is " + SizeText(cam) +
           " (they must match)";
  if (auto p = ImageProblem("idepth_var", k.idepth_var, CV_32FC1, true); !p.empty()) return p;
  if (!k.idepth_var.empty() && k.idepth_var.size() != k.idepth.size())
    return "idepth_var is " + SizeText(k.idepth_var) + " but idepth is " + SizeText(k.idepth);
  if (auto p = ImageProblem("grey", k.grey, CV_8UC1, true); !p.empty()) return p;
  if (auto p = ImageProblem("bgr", k.bgr, CV_8UC3, true); !p.empty()) return p;
  for (const cv::Mat* m : {&k.grey, &k.bgr})
    if (!m->empty() && m->size() != k.idepth.size())
      return std::string(m == &k.grey ? "grey" : "bgr") + " is " + SizeText(*m) +
             " but idepth is " + SizeText(k.idepth);
  return PoseProblem("T_world_cam", k.T_world_cam);
}

std::string CheckGround(const GroundEstimate& g) {
  if (!g.valid)
    return g.reason.empty() ? "valid is false but reason is empty (say why there is no plane)" : "";
  if (!g.plane.n.allFinite() || !std::isfinite(g.plane.d))
    return "plane is not finite in a valid estimate";
  if (std::abs(g.plane.n.norm() - 1) > kUnitTolerance)
    return "plane.n is not a unit normal (norm " + std::to_string(g.plane.n.norm()) + ")";
  if (!std::isfinite(g.pitch_rad) || !std::isfinite(g.roll_rad))
    return "pitch_rad or roll_rad is not finite in a valid estimate";
  return "";
}

std::string CheckObstacles(const ObstacleMask& m) {
  if (auto p = ImageProblem("detector", m.detector, CV_8UC1, true); !p.empty()) return p;
  if (!m.detector.empty() && m.detector.size() != kDetectorGrid)
    return "detector is " + SizeText(m.detector) + ", not the detector grid " +
           SizeText(kDetectorGrid);
  if (auto p = ImageProblem("full", m.full, CV_8UC1, true); !p.empty()) return p;
  if (auto p = ImageProblem("graded", m.graded, CV_8UC1, true); !p.empty()) return p;
  if (!m.graded.empty() && m.graded.size() != m.full.size())
    return "graded is " + SizeText(m.graded) + " but full is " + SizeText(m.full);
  if (m.data_seq > m.seq)
    return "data_seq " + std::to_string(m.data_seq) + " is after the packet's frame " +
           std::to_string(m.seq) + " (an age below 0)";
  return "";
}

std::string CheckCloud(const PointCloud& c) {
  if (!c.labels.empty() && c.labels.size() != c.points.size())
    return std::to_string(c.labels.size()) + " labels for " + std::to_string(c.points.size()) +
           " points";
  if (!c.colours.empty() && c.colours.size() != c.points.size())
    return std::to_string(c.colours.size()) + " colours for " + std::to_string(c.points.size()) +
           " points";
  return "";
}

std::string CheckTrail(const TrailEstimate& t) {
  if (auto p = ImageProblem("field", t.field, CV_32FC1, true); !p.empty()) return p;
  if (auto p = ImageProblem("region", t.region, CV_8UC1, true); !p.empty()) return p;
  if (t.obstacles_data_seq < -1 || t.obstacles_data_seq > t.seq)
    return "obstacles_data_seq is " + std::to_string(t.obstacles_data_seq) +
           ", not -1 (no mask) or a seq in [0, " + std::to_string(t.seq) +
           "] (a mask from the future)";
  if (!t.valid) return "";
  if (t.image_size.width <= 0 || t.image_size.height <= 0)
    return "image_size is " + SizeText(t.image_size) +
           " in a valid estimate (centroid and bbox are in its pixels)";
  if (t.region.empty()) return "region is empty in a valid estimate (the hypothesis' pixels)";
  if (!std::isfinite(t.centroid.x) || !std::isfinite(t.centroid.y) || !std::isfinite(t.bbox.x) ||
      !std::isfinite(t.bbox.y) || !std::isfinite(t.bbox.width) || !std::isfinite(t.bbox.height))
    return "centroid or bbox is not finite in a valid estimate";
  return "";
}

std::string CheckCommand(const DroneCommand& c) {
  if (!std::isfinite(c.forward_mps) || !std::isfinite(c.lateral_mps) ||
      !std::isfinite(c.yaw_rate_rps))
    return "a speed is not finite";
  return "";
}

}  // namespace

std::string PacketChecker::Check(const Packet& packet) {
  if (packet.seq < 0)
    return "seq is " + std::to_string(packet.seq) +
           " (a packet names the frame it describes; emit from process() stamps the trigger's)";
  if (auto* f = dynamic_cast<const Frame*>(&packet)) return CheckFrame(*f);
  if (auto* p = dynamic_cast<const CameraPose*>(&packet)) return CheckPose(*p);
  if (auto* k = dynamic_cast<const Keyframe*>(&packet)) {
    if (std::string why = CheckKeyframe(*k); !why.empty()) return why;
    // Revisions of one keyframe only grow, and the final one is the last (ground_ransac keeps the
    // newest revision; a later one after `final` would never be segmented again).
    auto it = keyframes_.find(k->id);
    if (it != keyframes_.end()) {
      if (it->second.final)
        return "keyframe " + std::to_string(k->id) + " revision " + std::to_string(k->revision) +
               " comes after its final revision " + std::to_string(it->second.revision);
      if (k->revision < it->second.revision)
        return "keyframe " + std::to_string(k->id) + " revision " + std::to_string(k->revision) +
               " comes after revision " + std::to_string(it->second.revision) +
               " (revisions only grow)";
    }
    keyframes_[k->id] = {k->revision, k->final};
    return "";
  }
  if (auto* g = dynamic_cast<const GroundEstimate*>(&packet)) return CheckGround(*g);
  if (auto* m = dynamic_cast<const ObstacleMask*>(&packet)) return CheckObstacles(*m);
  if (auto* c = dynamic_cast<const PointCloud*>(&packet)) return CheckCloud(*c);
  if (auto* t = dynamic_cast<const TrailEstimate*>(&packet)) return CheckTrail(*t);
  if (auto* d = dynamic_cast<const DroneCommand*>(&packet)) return CheckCommand(*d);
  return "";
}

std::string PacketCheckMessage(const std::string& node, const std::string& node_class,
                               const std::string& port, const Packet& packet,
                               const std::string& broken) {
  return "--check-packets: node '" + node + "' (" + node_class + ") emitted on '" + port + "' a " +
         packet.type_key() + " for frame " + std::to_string(packet.seq) +
         " that its consumers cannot use: " + broken;
}

}  // namespace trailscope::host
