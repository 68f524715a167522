// Error of an estimated ground plane against ground truth, both in camera coordinates with the
// conventions.md definitions: n·X + d = 0, n unit and pointing UP (towards the sky);
// pitch β = asin(−n_z) (positive nose down), roll ρ = atan2(n_x, −n_y) (positive when the up
// direction leans towards image +x).
#pragma once

#include <Eigen/Core>

namespace trailscope::eval {

// β = asin(−n_z) of the normalised n (n_z clamped to [−1, 1]). Throws std::invalid_argument for
// a zero or non-finite normal.
double PitchFromNormal(const Eigen::Vector3d& n);
// ρ = atan2(n_x, −n_y), in (−π, π].
double RollFromNormal(const Eigen::Vector3d& n);

struct GroundError {
  double normal_angle_rad = 0.0;  // angle between the two (up-pointing) normals, [0, π]
  double pitch_error_rad = 0.0;   // β_est − β_gt (signed)
  double roll_error_rad = 0.0;    // ρ_est − ρ_gt wrapped to (−π, π] (signed)
  double abs_pitch_error_rad = 0.0;
  double abs_roll_error_rad = 0.0;
};

// The normals need not be unit (they are normalised); a normal pointing down is NOT flipped — a
// down-pointing estimate is wrong by the convention and shows as an angle near π.
GroundError CompareGroundPlanes(const Eigen::Vector3d& n_estimated,
                                const Eigen::Vector3d& n_ground_truth);

}  // namespace trailscope::eval
