#pragma once
// A global parametric fisheye lens (SPEC §4): the baseline model and the
// shared unknown of the survey adjustment.
//
// From the normalised position (u, v) of a pixel (SPEC §2):
//   s = u - centre_u,  t = aspect * (v - centre_v)    (optical-centre offset, pixel aspect)
//   rho = |(s, t)|,    beta = atan2(t, s) + roll      (roll of the image about the optical axis)
//   alpha = (pi/2) (k1 rho + k3 rho^3 + k5 rho^5)     (radial polynomial; ideal lens: k1 = 1)
//   ray = (sin alpha cos beta, sin alpha sin beta, -cos alpha)   (lens frame)
// The template form is what Ceres differentiates.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "projection/lens_model.h"

namespace dome {

class JsonValue;

struct ParametricLensParams {
  double k1 = 1.0, k3 = 0.0, k5 = 0.0;  // radial polynomial
  double centre_u = 0.0;                // optical centre offset, normalised units (u right)
  double centre_v = 0.0;                // (v up: negative = image lower than the ideal)
  double roll_rad = 0.0;                // image roll about the optical axis
  double aspect = 1.0;                  // vertical / horizontal scale

  static constexpr int kSize = 7;
  std::array<double, kSize> to_array() const { return {k1, k3, k5, centre_u, centre_v, roll_rad, aspect}; }
  static ParametricLensParams from_array(const double* p) {
    return {p[0], p[1], p[2], p[3], p[4], p[5], p[6]};
  }
};

// The first steps of parametric_ray, which the survey adjustment shares
// (calib/survey_residuals.h): the offset, aspect-scaled position (s, t)
// turned by the roll to (x, y) = rho (cos beta, sin beta), and the radial
// polynomial.
template <typename T>
struct ParametricPosition {
  T x, y;  // (s, t) turned by the roll
  T rho2;  // s^2 + t^2
  T poly;  // k1 + k3 rho^2 + k5 rho^4 = alpha / (rho pi/2)
};

// The position of normalised (u, v) under parameters p (the
// ParametricLensParams array order).
template <typename T>
ParametricPosition<T> parametric_position(const T* p, const T& u, const T& v) {
  using std::cos;
  using std::sin;
  const T s = u - p[3];
  const T t = p[6] * (v - p[4]);
  const T rho2 = s * s + t * t;
  const T cr = cos(p[5]), sr = sin(p[5]);
  // Rotate (s, t) by roll instead of adding to atan2: smooth at rho = 0.
  return {cr * s - sr * t, sr * s + cr * t, rho2, p[0] + p[1] * rho2 + p[2] * rho2 * rho2};
}

// The ideal-equivalent position (a, b) = poly (x, y) = (alpha / (pi/2))
// (cos beta, sin beta) of (u, v): where the ideal lens (projection/ideal_lens.h)
// has the ray that this lens has at (u, v).
template <typename T>
Eigen::Matrix<T, 2, 1> parametric_ideal_position(const T* p, const T& u, const T& v) {
  const ParametricPosition<T> q = parametric_position(p, u, v);
  return Eigen::Matrix<T, 2, 1>(q.poly * q.x, q.poly * q.y);
}

// Lens-frame ray (unit) of normalised position (u, v) under parameters p.
// The same ray as the ideal lens's of parametric_ideal_position (to rounding:
// the operations differ, and files written with this one keep its digits).
template <typename T>
Eigen::Matrix<T, 3, 1> parametric_ray(const T* p, const T& u, const T& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const ParametricPosition<T> q = parametric_position(p, u, v);
  if (q.rho2 < T(1e-24)) return Eigen::Matrix<T, 3, 1>(T(0), T(0), T(-1));
  const T rho = sqrt(q.rho2);
  const T alpha = T(1.5707963267948966) * q.poly * rho;
  const T k = sin(alpha) / rho;
  return Eigen::Matrix<T, 3, 1>(k * q.x, k * q.y, -cos(alpha));
}

class ParametricLens final : public ParameterisedLens<ParametricLensParams> {
 public:
  using ParameterisedLens::ParameterisedLens;
  // Valid inside the image circle.
  std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const override;
  Eigen::Vector3d ray_from_normalised(const Eigen::Vector2d& uv) const;
};

nlohmann::json to_json(const ParametricLensParams& p);
// Every field required; throws InputError naming file, line and field.
ParametricLensParams parametric_lens_from_json(const JsonValue& j);

}  // namespace dome
