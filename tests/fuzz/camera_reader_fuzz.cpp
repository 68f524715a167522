// libFuzzer harness: the camera file reader (trailscope::load_camera: OpenCV FileStorage and ROS
// camera_info YAML). It must never crash or throw; a camera it accepts must pass
// CameraModel::check(), and a refusal must say why.
#include <trailscope/camera.h>

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The reader tells the two formats apart by content; .yaml is what both are called.
  const std::string path = trailscope::fuzz::WriteFile("camera.yaml", data, size);
  trailscope::CameraModel cam;
  std::string error;
  if (trailscope::load_camera(path, &cam, &error)) {
    if (const std::string problem = cam.check(); !problem.empty())
      trailscope::fuzz::Finding("accepted a camera that check() refuses: " + problem);
  } else if (error.empty()) {
    trailscope::fuzz::Finding("refused without a message");
  }
  return 0;
}
