#pragma once
// A subject's dome settings as the operator loads and saves them: eye
// height, the four SPIClops settings and the frame they were made for.
//   {"name": "s01", "eye_height_m": 1.2, "settings": [0.43, -0.28, 0, -0.6],
//    "frame": {"width": 1024, "height": 768, ...}}
// (optimise/, issue 6, owns the full profile; this reads and writes the
// fields the front end needs and keeps any others it finds.)

#include <nlohmann/json.hpp>
#include <string>

#include "projection/frame_geometry.h"
#include "projection/sweet_spot.h"

namespace dome::drive {

struct SubjectProfile {
  std::string name = "subject";
  double eye_height_m = 1.2;
  SweetSpotSettings settings{0.43, -0.28, 0.0, -0.6};
  FrameGeometry frame;
  nlohmann::json extra = nlohmann::json::object();  // fields we do not use, kept on save
};

// Throws InputError(file, 0, field, ...) for a missing file, bad JSON or a
// bad field.
SubjectProfile read_subject_profile(const std::string& path);
// Written atomically.
void write_subject_profile(const SubjectProfile& profile, const std::string& path);
// InputError unless the profile was made for `frame` ("the profile is for
// 800 x 600 frames, this display is 1024 x 768").
void check_profile_frame(const SubjectProfile& profile, const FrameGeometry& frame, const std::string& path);

}  // namespace dome::drive
