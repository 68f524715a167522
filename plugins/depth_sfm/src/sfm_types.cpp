#include "trailscope/depth_sfm/sfm_types.h"

namespace trailscope::depth_sfm {

Eigen::Matrix4d Sim3Pose::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = scale * rotation.toRotationMatrix();
  T.topRightCorner<3, 1>() = translation;
  return T;
}

}  // namespace trailscope::depth_sfm
