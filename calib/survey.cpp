#include "calib/survey.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "projection/angles.h"
#include "projection/csv.h"
#include "projection/error.h"
#include "projection/ideal_lens.h"
#include "projection/json_fields.h"
#include "projection/sphere.h"

namespace dome {

namespace {

constexpr double kDeg = kPi / 180.0;

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

// Splits "12°30'15.5\"" or "12:30:15.5" into up to three numeric parts.
bool split_dms(const std::string& s, std::vector<std::string>* parts) {
  static const char* const kDegree = "\xC2\xB0";  // UTF-8 degree sign
  std::string cur;
  int stage = 0;  // 0 degrees, 1 minutes, 2 seconds, 3 done
  bool colon = false, symbol = false;
  for (size_t i = 0; i < s.size();) {
    const char c = s[i];
    auto close = [&](int expected_stage) {
      if (stage != expected_stage || cur.empty()) return false;
      parts->push_back(cur);
      cur.clear();
      ++stage;
      return true;
    };
    if (s.compare(i, 2, kDegree) == 0 || c == 'd') {
      if (colon || !close(0)) return false;
      symbol = true;
      i += c == 'd' ? 1 : 2;
    } else if (c == '\'' || c == 'm') {
      if (colon || !close(1)) return false;
      symbol = true;
      ++i;
    } else if (c == '"' || c == 's') {
      if (colon || !close(2)) return false;
      symbol = true;
      ++i;
    } else if (c == ':') {
      if (symbol || stage >= 2 || !close(stage)) return false;
      colon = true;
      ++i;
    } else {
      if (stage == 3) return false;
      cur += c;
      ++i;
    }
  }
  if (!cur.empty()) {
    if (symbol || stage > 2) return false;  // "12°30" without the minute mark is ambiguous
    parts->push_back(cur);
  }
  return !parts->empty() && (colon || symbol);
}

}  // namespace

std::optional<double> parse_angle_deg(std::string_view text) {
  std::string s = trim(text);
  if (s.empty()) return std::nullopt;
  double value = 0.0;
  if (parse_finite_double(s, &value)) return value;
  double sign = 1.0;
  if (s[0] == '-' || s[0] == '+') {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s.erase(0, 1);
  }
  std::vector<std::string> parts;
  if (!split_dms(s, &parts)) return std::nullopt;
  double total = 0.0;
  for (size_t k = 0; k < parts.size(); ++k) {
    const std::string p = trim(parts[k]);
    if (p.empty() || p[0] == '-' || p[0] == '+') return std::nullopt;
    double v = 0.0;
    if (!parse_finite_double(p, &v) || v < 0.0) return std::nullopt;
    if (k > 0 && v >= 60.0) return std::nullopt;
    // Only the last part may have a fraction: "12.5°30'" is not a reading.
    if (k + 1 < parts.size() && p.find_first_of(".eE") != std::string::npos) return std::nullopt;
    total += v / std::pow(60.0, static_cast<double>(k));
  }
  return sign * total;
}

std::string format_dms(double degrees, int second_decimals) {
  const bool negative = degrees < 0.0;
  const double scale = std::pow(10.0, second_decimals);
  // Round in units of the last second digit so 59.96" never prints as 60.0".
  long long units = std::llround(std::fabs(degrees) * 3600.0 * scale);
  const long long per_deg = static_cast<long long>(3600.0 * scale), per_min = static_cast<long long>(60.0 * scale);
  const long long d = units / per_deg;
  units -= d * per_deg;
  const long long m = units / per_min;
  units -= m * per_min;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%lld\xC2\xB0%02lld'%0*.*f\"", negative ? "-" : "", d, m,
                second_decimals > 0 ? second_decimals + 3 : 2, second_decimals, units / scale);
  return buf;
}

LensPose SurveySetup::nominal_pose() const {
  LensPose p;
  p.position_m = lens_m;
  p.pitch_rad = lens_pitch_rad;
  p.roll_rad = lens_roll_rad;
  p.yaw_rad = lens_yaw_rad;
  return p;
}

const SurveySetup* Survey::find(const std::string& name) const {
  for (const auto& s : setups)
    if (s.name == name) return &s;
  return nullptr;
}

size_t Survey::point_count() const {
  size_t n = 0;
  for (const auto& s : setups) n += s.readings.size();
  return n;
}

namespace {

double json_angle_deg(const nlohmann::json& o, const char* key, const std::string& file, const std::string& path,
                      double limit) {
  const nlohmann::json& f = json_field(o, key, file, path);
  double v = 0.0;
  if (f.is_number()) {
    v = json_number(o, key, file, path);
  } else if (f.is_string()) {
    const auto a = parse_angle_deg(f.get<std::string>());
    if (!a) throw InputError(file, 0, path, "not an angle: '" + f.get<std::string>() + "' (degrees or D°M'S\")");
    v = *a;
  } else {
    throw InputError(file, 0, path, "need an angle in degrees (a number or a D°M'S\" string)");
  }
  if (std::fabs(v) > limit)
    throw InputError(file, 0, path, "angle " + std::to_string(v) + "° out of range (|angle| <= " +
                                        std::to_string(static_cast<int>(limit)) + "°)");
  return v;
}

void check_inside(const Eigen::Vector3d& p, double radius, const std::string& file, const std::string& path) {
  if (p.norm() >= radius)
    throw InputError(file, 0, path, "position is " + std::to_string(p.norm()) +
                                        " m from the sphere's centre: must lie inside the dome (radius " +
                                        std::to_string(radius) + " m)");
}

void read_points(SurveySetup* setup, const Survey& survey, const std::string& setup_path, int min_points) {
  const std::string& file = setup->points_path;
  const CsvFile csv = CsvFile::read(file);
  csv.require_header({"x_px", "y_px", "azimuth_deg", "elevation_deg"});
  std::map<std::pair<double, double>, int> seen;
  const LensPose pose = setup->nominal_pose();
  const Eigen::Matrix3d lens_from_dome = pose.dome_from_lens().transpose();
  for (const auto& rec : csv.records()) {
    SurveyReading r;
    r.line = rec.line;
    r.pixel = {csv.number(rec, 0), csv.number(rec, 1)};
    if (!survey.frame.in_frame(r.pixel))
      throw InputError(file, rec.line, "x_px", "pixel outside the " + std::to_string(survey.frame.width) + " x " +
                                                   std::to_string(survey.frame.height) + " frame");
    if (!survey.frame.in_circle(r.pixel))
      throw InputError(file, rec.line, "x_px", "pixel outside the image circle: no ray leaves the lens there");
    const char* names[2] = {"azimuth_deg", "elevation_deg"};
    double deg[2];
    for (int k = 0; k < 2; ++k) {
      const std::string cell = csv.text(rec, 2 + k);
      const auto a = parse_angle_deg(cell);
      if (!a)
        throw InputError(file, rec.line, names[k],
                         "not an angle: '" + cell + "' (decimal degrees, D°M'S\" or D:M:S; minutes, seconds < 60)");
      deg[k] = *a;
    }
    if (std::fabs(deg[0]) > 360.0)
      throw InputError(file, rec.line, "azimuth_deg", "azimuth " + csv.text(rec, 2) + " out of range [-360°, 360°]");
    if (std::fabs(deg[1]) > 90.0)
      throw InputError(file, rec.line, "elevation_deg",
                       "elevation " + csv.text(rec, 3) + " out of range [-90°, 90°]");
    r.azimuth_rad = deg[0] * kDeg;
    r.elevation_rad = deg[1] * kDeg;
    const auto key = std::make_pair(r.pixel.x(), r.pixel.y());
    const auto it = seen.find(key);
    if (it != seen.end())
      throw InputError(file, rec.line, "x_px", "duplicate pixel (" + csv.text(rec, 0) + ", " + csv.text(rec, 1) +
                                                   "), first read on line " + std::to_string(it->second));
    seen.emplace(key, rec.line);
    // Where the reading meets the dome, and whether the nominal lens could
    // have lit that point at all.
    const Eigen::Vector3d dir = direction_from_azel(r.azimuth_rad, r.elevation_rad);
    const auto t = ray_sphere_exit(setup->theodolite_m, dir, survey.radius_m);
    if (!t) throw InputError(file, rec.line, "azimuth_deg", "the reading's ray misses the dome");
    const Eigen::Vector3d p = setup->theodolite_m + *t * dir;
    const double alpha = projection_angle(lens_from_dome * (p - setup->lens_m));
    if (alpha > 100.0 * kDeg)
      throw InputError(file, rec.line, "azimuth_deg",
                       "the reading's ray meets the dome " + std::to_string(alpha / kDeg) +
                           "° off the lens axis, behind the projector: no pixel lights it (wrong sign or setup?)");
    setup->readings.push_back(r);
  }
  const int n = static_cast<int>(setup->readings.size());
  if (n < min_points)
    throw InputError(file, 0, "points", std::to_string(n) + " readings; the lens model needs at least N = " +
                                            std::to_string(min_points) + " per setup");
  // All points on one line: the pixel scatter has (almost) no second axis.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& r : setup->readings) mean += r.pixel;
  mean /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& r : setup->readings) cov += (r.pixel - mean) * (r.pixel - mean).transpose();
  cov /= n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  if (es.eigenvalues()(0) < 1.0)  // spread across the line below 1 px
    throw InputError(file, 0, "x_px,y_px",
                     "all " + std::to_string(n) + " points lie on one line: the grid must cover an area of the frame");
  (void)setup_path;
}

}  // namespace

Survey read_survey(const std::string& path, const SurveyReadOptions& options) {
  Survey s;
  s.path = path;
  const nlohmann::json root = read_json_file(path);
  if (!root.is_object()) throw InputError(path, 0, "", "need a JSON object with dome, frame and setups");
  const nlohmann::json& dome = json_field(root, "dome", path, "dome");
  if (!dome.is_object()) throw InputError(path, 0, "dome", "need an object {\"radius_m\": R}");
  s.radius_m = json_positive(dome, "radius_m", path, "dome.radius_m");
  const nlohmann::json& frame = json_field(root, "frame", path, "frame");
  if (!frame.is_object()) throw InputError(path, 0, "frame", "need an object (width, height, circle_centre_px, circle_radius_px)");
  s.frame = frame_geometry_from_json(frame, path, "frame");
  s.frame.validate(path);
  const nlohmann::json& setups = json_field(root, "setups", path, "setups");
  if (!setups.is_array() || setups.empty())
    throw InputError(path, 0, "setups", "need a non-empty array of setups");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::set<std::string> names;
  for (size_t i = 0; i < setups.size(); ++i) {
    const std::string sp = json_path("setups", i);
    const nlohmann::json& o = setups[i];
    if (!o.is_object()) throw InputError(path, 0, sp, "need an object");
    SurveySetup st;
    st.name = json_string(o, "name", path, json_path(sp, "name"));
    if (st.name.empty()) throw InputError(path, 0, json_path(sp, "name"), "empty setup name");
    if (!names.insert(st.name).second)
      throw InputError(path, 0, json_path(sp, "name"), "duplicate setup name '" + st.name + "'");
    st.theodolite_m = json_vector3(o, "theodolite_m", path, json_path(sp, "theodolite_m"));
    check_inside(st.theodolite_m, s.radius_m, path, json_path(sp, "theodolite_m"));
    st.lens_m = json_vector3(o, "lens_m", path, json_path(sp, "lens_m"));
    check_inside(st.lens_m, s.radius_m, path, json_path(sp, "lens_m"));
    st.lens_pitch_rad = json_angle_deg(o, "lens_pitch_deg", path, json_path(sp, "lens_pitch_deg"), 89.0) * kDeg;
    if (o.contains("lens_roll_deg"))
      st.lens_roll_rad = json_angle_deg(o, "lens_roll_deg", path, json_path(sp, "lens_roll_deg"), 45.0) * kDeg;
    if (o.contains("lens_yaw_deg"))
      st.lens_yaw_rad = json_angle_deg(o, "lens_yaw_deg", path, json_path(sp, "lens_yaw_deg"), 89.0) * kDeg;
    st.points_csv = json_string(o, "points_csv", path, json_path(sp, "points_csv"));
    if (st.points_csv.empty()) throw InputError(path, 0, json_path(sp, "points_csv"), "empty file name");
    st.points_path = (folder / st.points_csv).string();
    read_points(&st, s, sp, options.min_points);
    s.setups.push_back(std::move(st));
  }
  return s;
}

}  // namespace dome
