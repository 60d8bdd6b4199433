#include "calib/parametric_lens.h"

#include <nlohmann/json.hpp>

#include "projection/core/json.h"
#include "projection/core/units.h"

namespace dome {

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
  return {{"k1", p.k1},
          {"k3", p.k3},
          {"k5", p.k5},
          {"centre_u", p.centre_u},
          {"centre_v", p.centre_v},
          {"roll_deg", p.roll_rad / kDeg},
          {"aspect", p.aspect}};
}

ParametricLensParams parametric_lens_from_json(const JsonValue& j) {
  ParametricLensParams p;
  p.k1 = j["k1"].number();
  p.k3 = j["k3"].number();
  p.k5 = j["k5"].number();
  p.centre_u = j["centre_u"].number();
  p.centre_v = j["centre_v"].number();
  p.roll_rad = j["roll_deg"].number() * kDeg;
  p.aspect = j["aspect"].positive();
  return p;
}

}  // namespace dome
