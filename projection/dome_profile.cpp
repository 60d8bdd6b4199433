#include "projection/dome_profile.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "projection/error.h"
#include "projection/json_fields.h"

namespace dome {

void DomeProfile::validate(const std::string& file) const {
  const std::pair<const char*, double> fields[] = {
      {"radius_m", radius_m},
      {"rim_distance_m", rim_distance_m},
      {"centre_height_m", centre_height_m},
      {"mount.lens_height_above_bar_m", lens_height_above_bar_m},
      {"mount.lens_to_rim_offset_m", lens_to_rim_offset_m},
      {"eye_behind_lens_m", eye_behind_lens_m},
  };
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || !(value > 0)) {
      throw InputError(file, 0, name, "must be a positive length in metres, got " + std::to_string(value));
    }
  }
  if (rim_distance_m >= radius_m) {
    throw InputError(file, 0, "rim_distance_m", "the rim plane must cut the sphere: need rim_distance_m < radius_m");
  }
}

Eigen::Vector3d DomeProfile::lens_from_mount(double bar_m, double rail_m) const {
  const double above_centre = bar_m + lens_height_above_bar_m - centre_height_m;
  const double ahead_of_centre = rim_distance_m - lens_to_rim_offset_m - rail_m;
  return {0.0, above_centre, -ahead_of_centre};
}

Eigen::Vector3d DomeProfile::eye_from_level(double eye_level_m, const Eigen::Vector3d& lens_m,
                                            double eye_behind_m) const {
  return {0.0, eye_level_m - centre_height_m, lens_m.z() + eye_behind_m};
}

SweetSpotSettings DomeProfile::settings_from_positions(const Eigen::Vector3d& eye_m,
                                                       const Eigen::Vector3d& lens_m) const {
  return {eye_m.y() / radius_m, eye_m.z() / radius_m, lens_m.y() / radius_m, lens_m.z() / radius_m};
}

DomeProfile dome_profile_from_json(const nlohmann::json& j, const std::string& file) {
  DomeProfile p;
  p.radius_m = json_number(j, "radius_m", file, "");
  p.rim_distance_m = json_number(j, "rim_distance_m", file, "");
  p.centre_height_m = json_number(j, "centre_height_m", file, "");
  const auto& mount = json_field(j, "mount", file, "");
  p.lens_height_above_bar_m = json_number(mount, "lens_height_above_bar_m", file, "mount");
  p.lens_to_rim_offset_m = json_number(mount, "lens_to_rim_offset_m", file, "mount");
  p.eye_behind_lens_m = json_number(j, "eye_behind_lens_m", file, "");
  p.validate(file);
  return p;
}

DomeProfile read_dome_profile(const std::string& path) { return dome_profile_from_json(read_json_file(path), path); }

nlohmann::json to_json(const DomeProfile& p) {
  return {{"version", 1},
          {"radius_m", p.radius_m},
          {"rim_distance_m", p.rim_distance_m},
          {"centre_height_m", p.centre_height_m},
          {"mount", {{"lens_height_above_bar_m", p.lens_height_above_bar_m},
                     {"lens_to_rim_offset_m", p.lens_to_rim_offset_m}}},
          {"eye_behind_lens_m", p.eye_behind_lens_m}};
}

}  // namespace dome
