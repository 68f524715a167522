// Out-of-line virtual destructors anchor each packet type's vtable and type info in
// libtrailscope_core.so.
#include <trailscope/packets.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace trailscope {

Packet::~Packet() = default;
Frame::~Frame() = default;
CameraPose::~CameraPose() = default;
Keyframe::~Keyframe() = default;
GroundEstimate::~GroundEstimate() = default;
ObstacleMask::~ObstacleMask() = default;
PointCloud::~PointCloud() = default;
TrailEstimate::~TrailEstimate() = default;
Validation::~Validation() = default;
DroneCommand::~DroneCommand() = default;
DepthImage::~DepthImage() = default;
FlightState::~FlightState() = default;

const char* to_string(TrackingState s) { return ToString(s); }
const char* to_string(DepthDensity d) { return ToString(d); }
const char* to_string(ValidationStatus s) { return ToString(s); }

int Keyframe::points() const {
  if (idepth.empty()) return 0;
  int n = 0;
  for (int y = 0; y < idepth.rows; ++y) {
    const float* row = idepth.ptr<float>(y);
    for (int x = 0; x < idepth.cols; ++x) n += std::isfinite(row[x]) ? 1 : 0;
  }
  return n;
}

double Keyframe::coverage() const {
  return idepth.empty() ? 0.0 : static_cast<double>(points()) / static_cast<double>(idepth.total());
}

cv::Mat TrailEstimate::region_at_image_size() const {
  if (region.empty() || image_size.area() == 0) return cv::Mat();
  cv::Mat out;
  cv::resize(region, out, image_size, 0, 0, cv::INTER_NEAREST);
  return out;
}

}  // namespace trailscope
