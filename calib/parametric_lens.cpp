#include "calib/parametric_lens.h"

#include <nlohmann/json.hpp>

#include "projection/json_fields.h"

namespace dome {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

Eigen::Vector3d ParametricLens::ray_from_normalised(const Eigen::Vector2d& uv) const {
  const auto p = params_.to_array();
  return parametric_ray<double>(p.data(), uv.x(), uv.y());
}

std::optional<Eigen::Vector3d> ParametricLens::ray_from_pixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
  if (uv.squaredNorm() > 1.0) return std::nullopt;
  return ray_from_normalised(uv);
}

nlohmann::json to_json(const ParametricLensParams& p) {
  return {{"k1", p.k1},         {"k3", p.k3}, {"k5", p.k5}, {"centre_u", p.centre_u}, {"centre_v", p.centre_v},
          {"roll_deg", p.roll_rad / kDeg}, {"aspect", p.aspect}};
}

ParametricLensParams parametric_lens_from_json(const nlohmann::json& j, const std::string& file,
                                               const std::string& field) {
  ParametricLensParams p;
  p.k1 = json_number(j, "k1", file, json_path(field, "k1"));
  p.k3 = json_number(j, "k3", file, json_path(field, "k3"));
  p.k5 = json_number(j, "k5", file, json_path(field, "k5"));
  p.centre_u = json_number(j, "centre_u", file, json_path(field, "centre_u"));
  p.centre_v = json_number(j, "centre_v", file, json_path(field, "centre_v"));
  p.roll_rad = json_number(j, "roll_deg", file, json_path(field, "roll_deg")) * kDeg;
  p.aspect = json_positive(j, "aspect", file, json_path(field, "aspect"));
  return p;
}

}  // namespace dome
