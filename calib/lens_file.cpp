#include "calib/lens_file.h"

#include <cmath>

#include "projection/atomic_file.h"
#include "projection/error.h"
#include "projection/ideal_lens.h"
#include "projection/json_fields.h"
#include "projection/sphere.h"

namespace dome {

namespace {

constexpr double kDeg = kPi / 180.0;

nlohmann::json vec(const Eigen::Vector3d& v, double scale = 1.0) {
  return {v.x() * scale, v.y() * scale, v.z() * scale};
}

LensPose pose_from_json(const nlohmann::json& j, const std::string& file, const std::string& p) {
  LensPose pose;
  pose.position_m = json_vector3(j, "lens_m", file, json_path(p, "lens_m"));
  pose.pitch_rad = json_number(j, "lens_pitch_deg", file, json_path(p, "lens_pitch_deg")) * kDeg;
  pose.roll_rad = json_number(j, "lens_roll_deg", file, json_path(p, "lens_roll_deg")) * kDeg;
  pose.yaw_rad = json_number(j, "lens_yaw_deg", file, json_path(p, "lens_yaw_deg")) * kDeg;
  return pose;
}

}  // namespace

nlohmann::json to_json(const LensPose& pose) {
  return {{"lens_m", vec(pose.position_m)},
          {"lens_pitch_deg", pose.pitch_rad / kDeg},
          {"lens_roll_deg", pose.roll_rad / kDeg},
          {"lens_yaw_deg", pose.yaw_rad / kDeg}};
}

const LensSetup& LensFile::setup(const std::string& name) const {
  std::string known;
  for (const auto& s : setups) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError(path, 0, "setup", "unknown setup '" + name + "' (the lens file has: " + known + ")");
}

std::optional<Eigen::Vector3d> LensFile::dome_point(const LensSetup& s, const Eigen::Vector2d& pixel) const {
  const auto ray = lens->ray_from_pixel(pixel);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d d = s.pose.dome_from_lens() * *ray;
  const auto t = ray_sphere_exit(s.pose.position_m, d, dome_radius_m);
  if (!t) return std::nullopt;
  return Eigen::Vector3d(s.pose.position_m + *t * d);
}

nlohmann::json to_json(const LensFile& lf) {
  nlohmann::json cps = nlohmann::json::array();
  for (size_t i = 0; i < lf.lens->control_pixels().size(); ++i) {
    const auto& p = lf.lens->control_pixels()[i];
    const auto& ab = lf.lens->control_ab()[i];
    cps.push_back({p.x(), p.y(), ab.x(), ab.y()});
  }
  nlohmann::json setups = nlohmann::json::array();
  for (const auto& s : lf.setups) {
    nlohmann::json j = to_json(s.pose);
    j["name"] = s.name;
    j["theodolite_m"] = vec(s.theodolite_m);
    nlohmann::json nominal = to_json(s.nominal_pose);
    nominal["theodolite_m"] = vec(s.nominal_theodolite_m);
    j["nominal"] = nominal;
    j["sigma"] = {{"lens_mm", vec(s.sigma_lens_m, 1e3)},
                  {"theodolite_mm", vec(s.sigma_theodolite_m, 1e3)},
                  {"pitch_deg", s.sigma_pitch_rad / kDeg},
                  {"roll_deg", s.sigma_roll_rad / kDeg},
                  {"yaw_deg", s.sigma_yaw_rad / kDeg}};
    j["points"] = s.points;
    j["outliers"] = s.outliers;
    j["rms_mrad"] = s.rms_mrad;
    setups.push_back(j);
  }
  return {{"format", "dome-lens"},
          {"version", kLensFileVersion},
          {"frame", to_json(lf.frame)},
          {"dome", {{"radius_m", lf.dome_radius_m}}},
          {"parametric", to_json(lf.lens->parametric())},
          {"lwm",
           {{"n", lf.lens->n()},
            {"residual_of_parametric", lf.lens->residual_of_parametric()},
            {"control_points", cps}}},
          {"setups", setups},
          {"statistics", lf.statistics}};
}

LensFile lens_file_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, 0, "", "need a JSON object (a lens file from `dome lens fit`)");
  if (json_string(j, "format", file, "format") != "dome-lens")
    throw InputError(file, 0, "format", "not a lens file (need \"dome-lens\")");
  LensFile lf;
  lf.path = file;
  lf.version = json_int(j, "version", file, "version");
  if (lf.version != kLensFileVersion)
    throw InputError(file, 0, "version", "unsupported lens file version " + std::to_string(lf.version) +
                                             " (this build reads version " + std::to_string(kLensFileVersion) + ")");
  lf.frame = frame_geometry_from_json(json_field(j, "frame", file, "frame"), file, "frame");
  lf.dome_radius_m = json_positive(json_field(j, "dome", file, "dome"), "radius_m", file, "dome.radius_m");
  const ParametricLensParams par = parametric_lens_from_json(json_field(j, "parametric", file, "parametric"), file,
                                                             "parametric");
  const nlohmann::json& lwm = json_field(j, "lwm", file, "lwm");
  const int n = json_int(lwm, "n", file, "lwm.n");
  if (n < 6) throw InputError(file, 0, "lwm.n", "N must be at least 6");
  const nlohmann::json& res = json_field(lwm, "residual_of_parametric", file, "lwm.residual_of_parametric");
  if (!res.is_boolean()) throw InputError(file, 0, "lwm.residual_of_parametric", "need true or false");
  const nlohmann::json& cps = json_field(lwm, "control_points", file, "lwm.control_points");
  if (!cps.is_array()) throw InputError(file, 0, "lwm.control_points", "need an array of [x_px, y_px, a, b]");
  std::vector<Eigen::Vector2d> px, ab;
  for (size_t i = 0; i < cps.size(); ++i) {
    const auto& c = cps[i];
    if (!c.is_array() || c.size() != 4)
      throw InputError(file, 0, json_path("lwm.control_points", i), "need [x_px, y_px, a, b]");
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!c[k].is_number() || !std::isfinite(c[k].get<double>()))
        throw InputError(file, 0, json_path("lwm.control_points", i), "need 4 finite numbers");
      v[k] = c[k].get<double>();
    }
    px.emplace_back(v[0], v[1]);
    ab.emplace_back(v[2], v[3]);
  }
  try {
    lf.lens = std::make_shared<CalibratedLens>(lf.frame, par, px, ab, n, res.get<bool>());
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, "lwm.control_points", e.what());
  }
  const nlohmann::json& setups = json_field(j, "setups", file, "setups");
  if (!setups.is_array() || setups.empty()) throw InputError(file, 0, "setups", "need a non-empty array");
  for (size_t i = 0; i < setups.size(); ++i) {
    const std::string p = json_path("setups", i);
    const auto& o = setups[i];
    LensSetup s;
    s.name = json_string(o, "name", file, json_path(p, "name"));
    s.pose = pose_from_json(o, file, p);
    s.theodolite_m = json_vector3(o, "theodolite_m", file, json_path(p, "theodolite_m"));
    if (o.contains("nominal")) {
      s.nominal_pose = pose_from_json(o["nominal"], file, json_path(p, "nominal"));
      s.nominal_theodolite_m = json_vector3(o["nominal"], "theodolite_m", file, json_path(p, "nominal.theodolite_m"));
    }
    if (o.contains("sigma")) {
      const auto& sg = o["sigma"];
      const std::string sp = json_path(p, "sigma");
      s.sigma_lens_m = json_vector3(sg, "lens_mm", file, json_path(sp, "lens_mm")) * 1e-3;
      s.sigma_theodolite_m = json_vector3(sg, "theodolite_mm", file, json_path(sp, "theodolite_mm")) * 1e-3;
      s.sigma_pitch_rad = json_number(sg, "pitch_deg", file, json_path(sp, "pitch_deg")) * kDeg;
      s.sigma_roll_rad = json_number(sg, "roll_deg", file, json_path(sp, "roll_deg")) * kDeg;
      s.sigma_yaw_rad = json_number(sg, "yaw_deg", file, json_path(sp, "yaw_deg")) * kDeg;
    }
    if (o.contains("points")) s.points = json_int(o, "points", file, json_path(p, "points"));
    if (o.contains("outliers")) s.outliers = json_int(o, "outliers", file, json_path(p, "outliers"));
    if (o.contains("rms_mrad")) s.rms_mrad = json_number(o, "rms_mrad", file, json_path(p, "rms_mrad"));
    lf.setups.push_back(s);
  }
  if (j.contains("statistics")) lf.statistics = j["statistics"];
  return lf;
}

LensFile read_lens_file(const std::string& path) { return lens_file_from_json(read_json_file(path), path); }

void write_lens_file(const std::string& path, const LensFile& lens) {
  write_file_atomic(path, to_json(lens).dump(1) + "\n");
}

}  // namespace dome
