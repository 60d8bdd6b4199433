#include "calib/synthetic_survey.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "calib/calibrated_lens.h"
#include "calib/grid_frames.h"
#include "calib/survey.h"
#include "projection/angles.h"
#include "projection/atomic_file.h"
#include "projection/error.h"
#include "projection/ideal_lens.h"
#include "projection/json_fields.h"
#include "projection/sphere.h"

namespace dome {

namespace {
constexpr double kDeg = kPi / 180.0;
constexpr double kArcsec = kDeg / 3600.0;

nlohmann::json pose_json(const LensPose& p) {
  return {{"lens_m", {p.position_m.x(), p.position_m.y(), p.position_m.z()}},
          {"lens_pitch_deg", p.pitch_rad / kDeg},
          {"lens_roll_deg", p.roll_rad / kDeg},
          {"lens_yaw_deg", p.yaw_rad / kDeg}};
}

std::string number(double v, int digits = 12) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace

std::optional<Eigen::Vector3d> TrueLens::ray_from_pixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
  if (uv.squaredNorm() > 1.0) return std::nullopt;
  const auto p = params_.parametric.to_array();
  Eigen::Vector2d ab = ab_from_ray(parametric_ray<double>(p.data(), uv.x(), uv.y()));
  const double amp = params_.defect_amplitude;
  const double du = uv.x() - 0.4, dv = uv.y() - 0.3;
  const double g = std::exp(-(du * du + dv * dv) / (2.0 * 0.12 * 0.12));
  ab.x() += amp * g;
  ab.y() -= 0.6 * amp * g;
  return ray_from_ab(ab);
}

const TrueSetup& SurveyTruth::setup(const std::string& name, const std::string& file) const {
  std::string known;
  for (const auto& s : setups) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError(file, 0, "setup", "unknown setup '" + name + "' (known: " + known + ")");
}

nlohmann::json to_json(const SurveyTruth& t) {
  nlohmann::json setups = nlohmann::json::array();
  for (const auto& s : t.setups) {
    nlohmann::json j = pose_json(s.pose);
    j["name"] = s.name;
    j["theodolite_m"] = {s.theodolite_m.x(), s.theodolite_m.y(), s.theodolite_m.z()};
    setups.push_back(j);
  }
  return {{"format", "dome-survey-truth"},
          {"version", 1},
          {"frame", to_json(t.frame)},
          {"dome", {{"radius_m", t.radius_m}}},
          {"lens", {{"parametric", to_json(t.lens_params.parametric)}, {"defect_amplitude", t.lens_params.defect_amplitude}}},
          {"setups", setups}};
}

SurveyTruth survey_truth_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, 0, "", "need a JSON object");
  if (json_string(j, "format", file, "format") != "dome-survey-truth")
    throw InputError(file, 0, "format", "not a survey truth file (need \"dome-survey-truth\")");
  const int version = json_int(j, "version", file, "version");
  if (version != 1) throw InputError(file, 0, "version", "unsupported version " + std::to_string(version) + " (need 1)");
  SurveyTruth t;
  t.frame = frame_geometry_from_json(json_field(j, "frame", file, "frame"), file, "frame");
  t.radius_m = json_positive(json_field(j, "dome", file, "dome"), "radius_m", file, "dome.radius_m");
  const auto& lens = json_field(j, "lens", file, "lens");
  t.lens_params.parametric = parametric_lens_from_json(json_field(lens, "parametric", file, "lens.parametric"), file,
                                                       "lens.parametric");
  t.lens_params.defect_amplitude = json_number(lens, "defect_amplitude", file, "lens.defect_amplitude");
  const auto& setups = json_field(j, "setups", file, "setups");
  if (!setups.is_array() || setups.empty()) throw InputError(file, 0, "setups", "need a non-empty array");
  for (size_t i = 0; i < setups.size(); ++i) {
    const std::string p = json_path("setups", i);
    TrueSetup s;
    s.name = json_string(setups[i], "name", file, json_path(p, "name"));
    s.pose.position_m = json_vector3(setups[i], "lens_m", file, json_path(p, "lens_m"));
    s.pose.pitch_rad = json_number(setups[i], "lens_pitch_deg", file, json_path(p, "lens_pitch_deg")) * kDeg;
    s.pose.roll_rad = json_number(setups[i], "lens_roll_deg", file, json_path(p, "lens_roll_deg")) * kDeg;
    s.pose.yaw_rad = json_number(setups[i], "lens_yaw_deg", file, json_path(p, "lens_yaw_deg")) * kDeg;
    s.theodolite_m = json_vector3(setups[i], "theodolite_m", file, json_path(p, "theodolite_m"));
    t.setups.push_back(s);
  }
  return t;
}

SurveyTruth read_survey_truth(const std::string& path) { return survey_truth_from_json(read_json_file(path), path); }

std::vector<TrueSetup> nominal_synthetic_setups() {
  TrueSetup low;
  low.name = "low";  // fills the dome (Fig. 4.11, blue); SPEC §11's example
  low.pose.position_m = {0.0, -0.08, -0.45};
  low.pose.pitch_rad = 8.0 * kDeg;
  low.theodolite_m = {0.0, 0.02, -0.40};
  TrueSetup high;
  high.name = "high";  // raised to clear the legs (Fig. 4.11, green)
  high.pose.position_m = {0.0, 0.06, -0.42};
  high.pose.pitch_rad = 0.0;
  high.theodolite_m = {0.0, 0.12, -0.34};
  return {low, high};
}

SyntheticSurvey make_synthetic_survey(const SyntheticSurveyOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  SyntheticSurvey out;
  out.truth.frame = o.frame;
  out.truth.radius_m = o.radius_m;
  out.truth.lens_params = o.lens;
  const TrueLens lens(o.frame, o.lens);
  nlohmann::json setups = nlohmann::json::array();
  const auto designs = nominal_synthetic_setups();
  for (size_t k = 0; k < designs.size(); ++k) {
    TrueSetup truth = designs[k];
    // The rig as it really stood: levelled "by eye", so roll and yaw are off too.
    truth.pose.roll_rad = o.angle_error_deg * kDeg * normal(rng);
    truth.pose.yaw_rad = o.angle_error_deg * kDeg * normal(rng);
    // What the tape and protractor said.
    Eigen::Vector3d lens_read = truth.pose.position_m, theo_read = truth.theodolite_m;
    for (int a = 0; a < 3; ++a) lens_read[a] += o.position_error_mm * 1e-3 * normal(rng);
    for (int a = 0; a < 3; ++a) theo_read[a] += o.position_error_mm * 1e-3 * normal(rng);
    const double pitch_read = truth.pose.pitch_rad + o.angle_error_deg * kDeg * normal(rng);
    // The truth is what the nominal design plus the errors of the readings undo:
    // keep the design as the reading's mean by shifting truth, not the reading.
    truth.pose.position_m += truth.pose.position_m - lens_read;
    truth.theodolite_m += truth.theodolite_m - theo_read;
    truth.pose.pitch_rad += truth.pose.pitch_rad - pitch_read;
    lens_read = designs[k].pose.position_m;
    theo_read = designs[k].theodolite_m;
    const double pitch_nominal = designs[k].pose.pitch_rad;

    const Eigen::Matrix3d dome_from_lens = truth.pose.dome_from_lens();
    GridOptions grid;
    grid.spacing_px = o.grid_spacing_px;
    const auto pixels = grid_intersections(o.frame, static_cast<int>(k % 2), grid);
    std::string csv = "x_px,y_px,azimuth_deg,elevation_deg\n";
    std::vector<std::string> rows;
    for (const auto& px : pixels) {
      const auto ray = lens.ray_from_pixel(px);
      if (!ray) continue;
      const Eigen::Vector3d d = dome_from_lens * *ray;
      const double t = ray_sphere_exit_inside(truth.pose.position_m, d, o.radius_m);
      const Eigen::Vector3d p = truth.pose.position_m + t * d;
      if (p.z() > -o.rim_distance_m) continue;  // behind the rim: no screen there
      AzimuthElevation ae = azel_from_direction(p - truth.theodolite_m);
      ae.azimuth += o.noise_arcsec * kArcsec * normal(rng);
      ae.elevation += o.noise_arcsec * kArcsec * normal(rng);
      rows.push_back("");
      std::string& r = rows.back();
      r = number(px.x()) + "," + number(px.y()) + ",";
      // First setup in decimal degrees, second as the theodolite shows D°M'S".
      double az_deg = ae.azimuth / kDeg, el_deg = ae.elevation / kDeg;
      if (k % 2 == 0) {
        r += number(az_deg, 12) + "," + number(el_deg, 12);
      } else {
        r += format_dms(az_deg, 2) + "," + format_dms(el_deg, 2);
      }
    }
    if (k == 0 && o.outliers > 0 && !rows.empty()) {
      // Mistyped readings: rewrite a few rows with the azimuth off by outlier_deg.
      for (int m = 0; m < o.outliers; ++m) {
        const size_t idx = (2 * m + 1) * rows.size() / (2 * static_cast<size_t>(o.outliers));
        std::string& r = rows[idx];
        const size_t c1 = r.find(','), c2 = r.find(',', c1 + 1), c3 = r.find(',', c2 + 1);
        const double az = *parse_angle_deg(r.substr(c2 + 1, c3 - c2 - 1));
        r = r.substr(0, c2 + 1) + number(az + o.outlier_deg, 12) + r.substr(c3);
      }
    }
    for (const auto& r : rows) csv += r + "\n";
    const std::string name = truth.name + ".csv";
    out.csv_names.push_back(name);
    out.csv_texts.push_back(csv);
    setups.push_back({{"name", truth.name},
                      {"theodolite_m", {theo_read.x(), theo_read.y(), theo_read.z()}},
                      {"lens_m", {lens_read.x(), lens_read.y(), lens_read.z()}},
                      {"lens_pitch_deg", pitch_nominal / kDeg},
                      {"points_csv", name}});
    out.truth.setups.push_back(truth);
  }
  out.survey_json = {{"dome", {{"radius_m", o.radius_m}}}, {"frame", to_json(o.frame)}, {"setups", setups}};
  return out;
}

std::string write_synthetic_survey(const SyntheticSurvey& s, const std::string& folder) {
  std::filesystem::create_directories(folder);
  const std::filesystem::path dir(folder);
  for (size_t k = 0; k < s.csv_names.size(); ++k) write_file_atomic((dir / s.csv_names[k]).string(), s.csv_texts[k]);
  write_file_atomic((dir / "truth.json").string(), to_json(s.truth).dump(2) + "\n");
  const std::string path = (dir / "survey.json").string();
  write_file_atomic(path, s.survey_json.dump(2) + "\n");
  return path;
}

std::vector<Eigen::Vector2d> held_out_pixels(const FrameGeometry& frame, int spacing_px) {
  std::vector<Eigen::Vector2d> out;
  const double off = 0.25 * spacing_px;  // between grid 0 (offset 0) and grid 1 (offset 1/2)
  const double x0 = frame.centre_x_px + off - spacing_px * std::floor((frame.centre_x_px + off) / spacing_px);
  const double y0 = frame.centre_y_px + off - spacing_px * std::floor((frame.centre_y_px + off) / spacing_px);
  for (double y = y0; y < frame.height; y += spacing_px)
    for (double x = x0; x < frame.width; x += spacing_px)
      if (frame.in_circle({x, y})) out.push_back({x, y});
  return out;
}

}  // namespace dome
