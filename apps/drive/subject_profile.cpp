#include "apps/drive/subject_profile.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "projection/atomic_file.h"
#include "projection/error.h"

namespace dome::drive {

SubjectProfile read_subject_profile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the subject profile; check the path");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  SubjectProfile p;
  p.extra = j;
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw InputError(path, 0, "name", "expected a string");
    p.name = j["name"];
  }
  if (j.contains("eye_height_m")) {
    if (!j["eye_height_m"].is_number() || !(j["eye_height_m"].get<double>() > 0))
      throw InputError(path, 0, "eye_height_m", "expected a positive number of metres");
    p.eye_height_m = j["eye_height_m"];
  }
  if (j.contains("settings")) {
    const auto& s = j["settings"];
    if (!s.is_array() || s.size() != 4 || !s[0].is_number() || !s[1].is_number() || !s[2].is_number() ||
        !s[3].is_number())
      throw InputError(path, 0, "settings", "expected [EY, EZ, LY, LZ], four numbers");
    p.settings = {s[0], s[1], s[2], s[3]};
    p.settings.validate(path, "settings");
  }
  if (j.contains("frame")) p.frame = frame_geometry_from_json(j["frame"], path, "frame");
  for (const char* k : {"name", "eye_height_m", "settings", "frame"}) p.extra.erase(k);
  return p;
}

void write_subject_profile(const SubjectProfile& p, const std::string& path) {
  nlohmann::json j = p.extra;
  j["name"] = p.name;
  j["eye_height_m"] = p.eye_height_m;
  j["settings"] = {p.settings.ey, p.settings.ez, p.settings.ly, p.settings.lz};
  j["frame"] = to_json(p.frame);
  write_file_atomic(path, j.dump(2) + "\n");
}

void check_profile_frame(const SubjectProfile& p, const FrameGeometry& frame, const std::string& path) {
  if (p.frame == frame) return;
  std::ostringstream m;
  m << "the profile is for " << p.frame.width << " x " << p.frame.height << " frames (circle radius "
    << p.frame.radius_px << " px), this display is " << frame.width << " x " << frame.height << " (radius "
    << frame.radius_px << " px); re-run the subject's settings for this frame size or pass matching --width/--height";
  throw InputError(path, 0, "frame", m.str());
}

}  // namespace dome::drive
