#include "optimise/mount_positions.h"

#include <cmath>
#include <string>

#include "projection/core/error.h"
#include "projection/ideal_lens.h"

namespace dome {

LensPose lens_pose_from_mount(const DomeProfile& profile, double bar_m, double rail_m, double pitch_deg) {
  if (!std::isfinite(bar_m)) throw InputError("", 0, "bar_m", "must be a finite length in metres");
  if (!std::isfinite(rail_m)) throw InputError("", 0, "rail_m", "must be a finite length in metres");
  if (!std::isfinite(pitch_deg)) throw InputError("", 0, "pitch_deg", "must be a finite angle in degrees");
  LensPose pose;
  pose.position_m = profile.lens_from_mount(bar_m, rail_m);
  pose.pitch_rad = pitch_deg * kPi / 180.0;
  if (!(pose.position_m.norm() < 0.95 * profile.radius_m)) {
    throw InputError("", 0, "bar_m",
                     "bar " + std::to_string(bar_m) + " m and rail " + std::to_string(rail_m) +
                         " m put the lens outside the dome (|L| = " + std::to_string(pose.position_m.norm()) +
                         " m)");
  }
  return pose;
}

Eigen::Vector3d subject_eye(const DomeProfile& profile, double eye_level_m, const LensPose& lens,
                            double eye_distance_m, double bound) {
  if (!std::isfinite(eye_level_m))
    throw InputError("", 0, "eye_level_m", "must be a finite height in metres");
  if (!std::isfinite(eye_distance_m) || !(eye_distance_m > 0.0)) {
    throw InputError(
        "", 0, "eye_distance_m",
        "the eye must sit behind the lens: need a distance > 0 m, got " + std::to_string(eye_distance_m));
  }
  const Eigen::Vector3d eye = profile.eye_from_level(eye_level_m, lens.position_m, eye_distance_m);
  if (!(eye.norm() < bound * profile.radius_m)) {
    // The eye level range that stays inside, at this distance behind the lens.
    const double z = eye.z();
    const double r = bound * profile.radius_m;
    std::string range;
    if (std::abs(z) < r) {
      const double dy = std::sqrt(r * r - z * z);
      range = "; at this distance the eye level must lie in (" +
              std::to_string(profile.centre_height_m - dy) + ", " +
              std::to_string(profile.centre_height_m + dy) + ") m";
    }
    throw InputError("", 0, "eye_level_m",
                     "eye level " + std::to_string(eye_level_m) + " m puts the eye outside the dome (|E| = " +
                         std::to_string(eye.norm()) + " m, limit " + std::to_string(r) + " m)" + range);
  }
  return eye;
}

}  // namespace dome
