#include "projection/lens_pose.h"

#include <nlohmann/json.hpp>

#include "projection/core/json.h"
#include "projection/core/units.h"

namespace dome {

nlohmann::json to_json(const LensPose& pose) {
  return {{"lens_m", {pose.position_m.x(), pose.position_m.y(), pose.position_m.z()}},
          {"lens_pitch_deg", pose.pitch_rad / kDeg},
          {"lens_roll_deg", pose.roll_rad / kDeg},
          {"lens_yaw_deg", pose.yaw_rad / kDeg}};
}

LensPose lens_pose_from_json(const JsonValue& j) {
  LensPose pose;
  pose.position_m = j["lens_m"].vector3();
  pose.pitch_rad = j["lens_pitch_deg"].number() * kDeg;
  pose.roll_rad = j["lens_roll_deg"].number() * kDeg;
  pose.yaw_rad = j["lens_yaw_deg"].number() * kDeg;
  return pose;
}

}  // namespace dome
