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

// Unit ray (lens frame) of a normalised image position.
inline Eigen::Vector3d ray_from_normalised(const Eigen::Vector2d& uv) {
  const double rho = uv.norm();
  const double alpha = rho * kHalfPi;
  // sin(alpha)/rho tends to pi/2 at the centre; use the limit there.
  const double s = rho > 1e-12 ? std::sin(alpha) / rho : kHalfPi;
  return {s * uv.x(), s * uv.y(), -std::cos(alpha)};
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
