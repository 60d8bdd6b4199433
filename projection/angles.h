#pragma once
// Azimuth and elevation of a direction in the dome frame (SPEC §2):
// d = (cos el sin az, sin el, -cos el cos az); azimuth positive to the right
// of the forward direction -z, elevation positive up. Theodolite readings
// and observation angles are in this sense.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>

namespace dome {

struct AzimuthElevation {
  double azimuth = 0.0;    // radians, atan2(d.x, -d.z)
  double elevation = 0.0;  // radians, asin(d.y / |d|)
};

inline AzimuthElevation azel_from_direction(const Eigen::Vector3d& d) {
  // atan2 of the horizontal length instead of asin: exact near the zenith.
  return {std::atan2(d.x(), -d.z()), std::atan2(d.y(), std::hypot(d.x(), d.z()))};
}

inline Eigen::Vector3d direction_from_azel(double azimuth, double elevation) {
  const double ce = std::cos(elevation);
  return {ce * std::sin(azimuth), std::sin(elevation), -ce * std::cos(azimuth)};
}

inline Eigen::Vector3d direction_from_azel(const AzimuthElevation& a) {
  return direction_from_azel(a.azimuth, a.elevation);
}

// Angle between two directions (radians), accurate for small angles.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace dome
