#pragma once
// A subject's dome settings as a file (versioned JSON), so a clinician can
// store them with the session and load them next time:
//   {"format": "dome-subject", "version": 1, "name": "...",
//    "eye_level_m": 1.2, "eye_distance_m": 0.3,
//    "lens": {"file": "L.json", "setup": "low"}            (a survey setup)
//         or {"mount": {"bar_m": .., "rail_m": .., "pitch_deg": ..}},
//    "settings": {"EY", "EZ", "LY", "LZ"},                  (2 decimals, as entered in SPIClops)
//    "settings_full": {"EY", "EZ", "LY", "LZ"},
//    "mean_error_rad", "lost", "geometric_error_rad", "exact_error_rad"}

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "projection/sweet_spot.h"

namespace dome {

constexpr int kSubjectProfileVersion = 1;

struct MountReadings {
  double bar_m = 0.0;
  double rail_m = 0.0;
  double pitch_deg = 0.0;
};

struct SubjectProfile {
  std::string name;
  double eye_level_m = 1.2;
  double eye_distance_m = 0.30;
  std::string lens_file;                // may be empty (ideal lens)
  std::string setup;                    // a survey setup, or empty when mount is set
  std::optional<MountReadings> mount;
  SweetSpotSettings settings;           // rounded to 2 decimals
  SweetSpotSettings settings_full;
  double mean_error_rad = 0.0;
  int lost = 0;
  double geometric_error_rad = 0.0;
  double exact_error_rad = 0.0;
};

nlohmann::json to_json(const SubjectProfile& profile);
// Throws InputError naming file and field.
SubjectProfile subject_profile_from_json(const nlohmann::json& j, const std::string& file);
SubjectProfile read_subject_profile(const std::string& path);
void write_subject_profile(const std::string& path, const SubjectProfile& profile);  // atomically

}  // namespace dome
