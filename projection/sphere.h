#pragma once
// Where a ray from inside the dome's sphere meets the sphere.

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace dome {

// Distance t > 0 along the unit direction `dir` from `origin` to the sphere
// |x| = radius. Returns nothing if the ray misses (possible only when the
// origin is outside the sphere) or meets it only behind the origin.
inline std::optional<double> ray_sphere_exit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                             double radius) {
  // t^2 + 2 b t + c = 0 with b = o.d, c = |o|^2 - R^2.
  const double b = origin.dot(dir);
  const double c = origin.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  // The far root -b + root, written without cancellation when b > 0.
  const double t = b > 0.0 ? -c / (b + root) : root - b;
  if (!(t > 0.0)) return std::nullopt;
  return t;
}

// For an origin strictly inside the sphere the ray always exits: the
// unchecked form used in inner loops.
inline double ray_sphere_exit_inside(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double radius) {
  const double b = origin.dot(dir);
  const double c = origin.squaredNorm() - radius * radius;  // < 0
  const double root = std::sqrt(b * b - c);
  return b > 0.0 ? -c / (b + root) : root - b;
}

}  // namespace dome
