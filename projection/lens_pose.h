#pragma once
// Where a projector lens sits in the dome and how it is turned (SPEC §2
// "Lens frame"). At zero angles the lens axes are the dome axes and the
// optical axis is -z.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json_fwd.hpp>

namespace dome {

class JsonValue;

struct LensPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // lens centre, dome frame, metres
  double pitch_rad = 0.0;                                // about x; positive raises the optical axis
  double roll_rad =
      0.0;  // about the optical axis; positive turns the image counter-clockwise seen from behind the lens
  double yaw_rad = 0.0;  // about y; positive turns the optical axis to the right (positive azimuth)

  // Rotation taking lens-frame rays to dome-frame rays:
  // yaw . pitch . roll, with roll about +z (the axis pointing back at the
  // projector), pitch about +x, yaw about -y.
  Eigen::Matrix3d dome_from_lens() const {
    return (Eigen::AngleAxisd(-yaw_rad, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()))
        .toRotationMatrix();
  }
};

// dome_from_lens() * lens_vector for any scalar type (Ceres differentiates it
// with Jets): the same three rotations, applied one after the other. Two forms
// of one rotation, as ceres/rotation.h has AngleAxisRotatePoint beside
// AngleAxisToRotationMatrix; tests/projection/lens_pose_test.cpp checks that
// they agree.
template <typename T>
Eigen::Matrix<T, 3, 1> rotate_dome_from_lens(const T& pitch_rad, const T& roll_rad, const T& yaw_rad,
                                             const Eigen::Matrix<T, 3, 1>& lens_vector) {
  using std::cos;
  using std::sin;
  const Eigen::Matrix<T, 3, 1>& v = lens_vector;
  const T cr = cos(roll_rad), sr = sin(roll_rad);
  const T x1 = cr * v.x() - sr * v.y(), y1 = sr * v.x() + cr * v.y(), z1 = v.z();  // roll about +z
  const T cp = cos(pitch_rad), sp = sin(pitch_rad);
  const T x2 = x1, y2 = cp * y1 - sp * z1, z2 = sp * y1 + cp * z1;  // pitch about +x
  const T cy = cos(yaw_rad), sy = -sin(yaw_rad);                    // yaw about -y
  return {cy * x2 + sy * z2, y2, -sy * x2 + cy * z2};
}

// {"lens_m": [x, y, z], "lens_pitch_deg", "lens_roll_deg", "lens_yaw_deg"}:
// the keys of lens files, survey truth and subject profiles.
nlohmann::json to_json(const LensPose& pose);
LensPose lens_pose_from_json(const JsonValue& j);  // every key required

}  // namespace dome
