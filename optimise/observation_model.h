#pragma once
// Where a frame pixel is seen (SPEC §6 "Simulated observation"): the lens
// model's ray for the pixel, turned into the dome by the lens pose, meets the
// screen's sphere from the lens position; the observer sees that dome point
// from the eye. A pixel is lost when the lens model has no ray for it
// (outside the calibrated area) or its dome point is off the screen (behind
// the rim plane).
//
// The same class serves two roles: with the calibrated lens and its refined
// pose it is what the clinician's software can predict; with a synthetic
// survey's true lens and poses it is the judge of any drawing.

#include <Eigen/Core>
#include <optional>

#include "projection/angles.h"
#include "projection/dome_profile.h"
#include "projection/lens_model.h"
#include "projection/lens_pose.h"

namespace dome {

class ObservationModel {
 public:
  // Keeps a reference to `lens` (which must outlive this object). Throws
  // InputError if the eye or the lens is not inside the dome's sphere.
  ObservationModel(const DomeProfile& profile, const LensModel& lens, const LensPose& pose,
                   const Eigen::Vector3d& eye_m);

  const DomeProfile& profile() const { return profile_; }
  const LensModel& lens() const { return *lens_; }
  const LensPose& pose() const { return pose_; }
  const Eigen::Vector3d& eye_m() const { return eye_m_; }
  const Eigen::Matrix3d& dome_from_lens() const { return dome_from_lens_; }

  // The dome point (metres) a frame pixel lights, or nothing if lost.
  std::optional<Eigen::Vector3d> dome_point_from_pixel(const Eigen::Vector2d& pixel) const {
    const auto ray = lens_->ray_from_pixel(pixel);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d d = (dome_from_lens_ * *ray).normalized();
    const Eigen::Vector3d& l = pose_.position_m;
    const double b = l.dot(d);
    const double c = l.squaredNorm() - profile_.radius_m * profile_.radius_m;  // < 0: lens inside
    const double root = std::sqrt(b * b - c);
    const double t = b > 0.0 ? -c / (b + root) : root - b;
    const Eigen::Vector3d p = l + t * d;
    if (!profile_.on_screen(p)) return std::nullopt;
    return p;
  }

  // The direction (unit, dome frame) from the eye to where a pixel is seen.
  std::optional<Eigen::Vector3d> observed_from_pixel(const Eigen::Vector2d& pixel) const {
    const auto p = dome_point_from_pixel(pixel);
    if (!p) return std::nullopt;
    return (*p - eye_m_).normalized();
  }

 private:
  DomeProfile profile_;
  const LensModel* lens_;
  LensPose pose_;
  Eigen::Vector3d eye_m_;
  Eigen::Matrix3d dome_from_lens_;
};

// Distance between two directions in the (azimuth, elevation) plane, the
// thesis's measure (section 4.4: "treating the azimuth-elevation
// coordinates as a Cartesian plane").
inline double azel_distance(const AzimuthElevation& a, const AzimuthElevation& b) {
  return std::hypot(a.azimuth - b.azimuth, a.elevation - b.elevation);
}

}  // namespace dome
