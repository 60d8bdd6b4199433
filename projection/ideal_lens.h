#pragma once
// The ideal equidistant fisheye lens that the stitcher assumes (SPEC §2):
// the projection angle from the optical axis is alpha = rho * pi/2, where rho
// is the normalised distance from the image-circle centre, so the circle
// spans 180 degrees. In the lens frame the optical axis is -z and the ray of
// normalised position (u, v) = rho (cos beta, sin beta) is
// (sin alpha cos beta, sin alpha sin beta, -cos alpha).
//
// These are inline: they sit in the inner loop of every map and warp table.

#include <Eigen/Core>
#include <cmath>

#include "projection/core/units.h"
#include "projection/frame_geometry.h"

namespace dome {

// Unit ray (lens frame) of the normalised image position (u, v), for any
// scalar type: the survey adjustment differentiates it with Ceres Jets
// (calib/survey_residuals.h).
template <typename T>
Eigen::Matrix<T, 3, 1> ray_from_normalised(const T& u, const T& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T rho2 = u * u + v * v;
  // sin(alpha)/rho tends to pi/2 at the centre and cos(alpha) is 1 in double
  // for rho < 1e-12; taking the limit there also keeps sqrt's derivative at 0
  // out of a Jet. (NaN goes on to give NaN.)
  if (rho2 < T(1e-24)) return {T(kHalfPi) * u, T(kHalfPi) * v, T(-1.0)};
  const T rho = sqrt(rho2);
  const T alpha = rho * T(kHalfPi);
  const T s = sin(alpha) / rho;
  return {s * u, s * v, -cos(alpha)};
}

inline Eigen::Vector3d ray_from_normalised(const Eigen::Vector2d& uv) {
  return ray_from_normalised(uv.x(), uv.y());
}

// Normalised image position of a ray (lens frame; need not be unit length).
// Defined for every direction but +z itself (alpha = 180 degrees).
inline Eigen::Vector2d normalised_from_ray(const Eigen::Vector3d& ray) {
  // sqrt, not std::hypot: no overflow is possible here and hypot costs 4x.
  const double lateral = std::sqrt(ray.x() * ray.x() + ray.y() * ray.y());
  // atan2 keeps full precision near the axis, where acos(-z) would not.
  const double alpha = std::atan2(lateral, -ray.z());
  const double rho = alpha / kHalfPi;
  // rho/lateral tends to (2/pi)/|ray| on the axis.
  const double k = lateral > 1e-300 ? rho / lateral : 1.0 / (kHalfPi * ray.norm());
  return {k * ray.x(), k * ray.y()};
}

// Projection angle alpha (radians, 0 on the optical axis) of a ray.
inline double projection_angle(const Eigen::Vector3d& ray) {
  return std::atan2(std::sqrt(ray.x() * ray.x() + ray.y() * ray.y()), -ray.z());
}

inline Eigen::Vector3d ray_from_pixel(const FrameGeometry& frame, const Eigen::Vector2d& pixel) {
  return ray_from_normalised(frame.normalised_from_pixel(pixel));
}

inline Eigen::Vector2d pixel_from_ray(const FrameGeometry& frame, const Eigen::Vector3d& ray) {
  return frame.pixel_from_normalised(normalised_from_ray(ray));
}

}  // namespace dome
