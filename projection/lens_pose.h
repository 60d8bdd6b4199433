#pragma once
// Where a projector lens sits in the dome and how it is turned (SPEC §2
// "Lens frame"). At zero angles the lens axes are the dome axes and the
// optical axis is -z.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

namespace dome {

class JsonValue;

struct LensPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // lens centre, dome frame, metres
  double pitch_rad = 0.0;  // about x; positive raises the optical axis
  double roll_rad = 0.0;   // about the optical axis; positive turns the image counter-clockwise seen from behind the lens
  double yaw_rad = 0.0;    // about y; positive turns the optical axis to the right (positive azimuth)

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

// {"lens_m": [x, y, z], "lens_pitch_deg", "lens_roll_deg", "lens_yaw_deg"}:
// the keys of lens files, survey truth and subject profiles.
nlohmann::json to_json(const LensPose& pose);
LensPose lens_pose_from_json(const JsonValue& j);  // every key required

}  // namespace dome
