#include "optimise/subject_profile.h"

#include <nlohmann/json.hpp>

#include "projection/atomic_file.h"
#include "projection/error.h"
#include "projection/json_fields.h"

namespace dome {
namespace {

nlohmann::json settings_json(const SweetSpotSettings& s) {
  return {{"EY", s.ey}, {"EZ", s.ez}, {"LY", s.ly}, {"LZ", s.lz}};
}

SweetSpotSettings settings_from(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto& o = json_field(j, key, file, "");
  SweetSpotSettings s{json_number(o, "EY", file, key), json_number(o, "EZ", file, key),
                      json_number(o, "LY", file, key), json_number(o, "LZ", file, key)};
  s.validate(file, key);
  return s;
}

}  // namespace

nlohmann::json to_json(const SubjectProfile& p) {
  nlohmann::json lens = nlohmann::json::object();
  if (!p.lens_file.empty()) lens["file"] = p.lens_file;
  if (p.mount) {
    lens["mount"] = {{"bar_m", p.mount->bar_m}, {"rail_m", p.mount->rail_m}, {"pitch_deg", p.mount->pitch_deg}};
  } else {
    lens["setup"] = p.setup;
  }
  return {{"format", "dome-subject"},
          {"version", kSubjectProfileVersion},
          {"name", p.name},
          {"eye_level_m", p.eye_level_m},
          {"eye_distance_m", p.eye_distance_m},
          {"lens", lens},
          {"settings", settings_json(p.settings)},
          {"settings_full", settings_json(p.settings_full)},
          {"mean_error_rad", p.mean_error_rad},
          {"lost", p.lost},
          {"geometric_error_rad", p.geometric_error_rad},
          {"exact_error_rad", p.exact_error_rad}};
}

SubjectProfile subject_profile_from_json(const nlohmann::json& j, const std::string& file) {
  if (json_string(j, "format", file, "") != "dome-subject") {
    throw InputError(file, 0, "format", "not a subject profile: expected \"dome-subject\"");
  }
  const int version = json_int(j, "version", file, "");
  if (version != kSubjectProfileVersion) {
    throw InputError(file, 0, "version",
                     "subject profile version " + std::to_string(version) + " is not supported (this build reads " +
                         std::to_string(kSubjectProfileVersion) + ")");
  }
  SubjectProfile p;
  p.name = json_string(j, "name", file, "");
  p.eye_level_m = json_positive(j, "eye_level_m", file, "");
  p.eye_distance_m = json_positive(j, "eye_distance_m", file, "");
  const auto& lens = json_field(j, "lens", file, "");
  if (lens.contains("file")) p.lens_file = json_string(lens, "file", file, "lens");
  if (lens.contains("mount")) {
    const auto& m = json_field(lens, "mount", file, "lens");
    p.mount = MountReadings{json_number(m, "bar_m", file, "lens.mount"), json_number(m, "rail_m", file, "lens.mount"),
                            json_number(m, "pitch_deg", file, "lens.mount")};
  } else {
    p.setup = json_string(lens, "setup", file, "lens");
  }
  p.settings = settings_from(j, "settings", file);
  p.settings_full = settings_from(j, "settings_full", file);
  p.mean_error_rad = json_non_negative(j, "mean_error_rad", file, "");
  p.lost = json_int(j, "lost", file, "");
  p.geometric_error_rad = json_non_negative(j, "geometric_error_rad", file, "");
  p.exact_error_rad = json_non_negative(j, "exact_error_rad", file, "");
  return p;
}

SubjectProfile read_subject_profile(const std::string& path) {
  return subject_profile_from_json(read_json_file(path), path);
}

void write_subject_profile(const std::string& path, const SubjectProfile& profile) {
  write_file_atomic(path, to_json(profile).dump(2) + "\n");
}

}  // namespace dome
