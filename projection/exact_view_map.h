#pragma once
// Exact mode of the stitcher (SPEC §7b): a frame built for a known lens,
// lens pose and eye, with no fudge factors. For each output pixel the lens
// model's ray, turned into the dome by the pose, meets the screen's sphere
// from the lens position; the frame shows there the scene in the direction
// from the eye to that dome point. Pixels whose ray leaves the lens model's
// valid (calibrated) area, or whose dome point is off the screen (behind the
// rim plane), show the background.
//
// The inverse, pixel_from_view, answers "where does this frame draw the
// scene direction v?" by solving lens-ray(p) = target for p with a few
// Newton steps from the ideal lens's pixel; the per-subject evaluation and
// the size and distance pipeline use it for single points.

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "projection/dome_profile.h"
#include "projection/lens_model.h"
#include "projection/lens_pose.h"
#include "projection/view_map.h"

namespace dome {

class ExactViewMap final : public ViewMap {
 public:
  // Throws InputError if the eye or the lens is not inside the sphere, or the
  // eye is not behind the lens (EZ > LZ).
  ExactViewMap(std::shared_ptr<const LensModel> lens, const LensPose& pose, const Eigen::Vector3d& eye_m,
               const DomeProfile& profile);

  const FrameGeometry& frame() const override { return lens_->frame(); }
  std::optional<Eigen::Vector3d> view_from_pixel(const Eigen::Vector2d& pixel) const override {
    const auto p = dome_point_from_pixel(pixel);
    if (!p) return std::nullopt;
    return *p - eye_m_;
  }

  // The dome point (metres) a pixel lights, or nothing (background).
  std::optional<Eigen::Vector3d> dome_point_from_pixel(const Eigen::Vector2d& pixel) const {
    if (!lens_->frame().in_frame(pixel)) return std::nullopt;
    const auto ray = lens_->ray_from_pixel(pixel);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d d = (dome_from_lens_ * *ray).normalized();
    const Eigen::Vector3d& l = pose_.position_m;
    const double b = l.dot(d);
    const double c = l.squaredNorm() - profile_.radius_m * profile_.radius_m;
    const double root = std::sqrt(b * b - c);
    const Eigen::Vector3d point = l + (b > 0.0 ? -c / (b + root) : root - b) * d;
    if (!profile_.on_screen(point)) return std::nullopt;
    return point;
  }

  // The pixel at which this frame shows the scene direction `view` (dome
  // frame, any length), or nothing if no pixel of the frame shows it.
  // Converged to 1e-9 px; Newton from the ideal lens's pixel, with a
  // finite-difference Jacobian.
  std::optional<Eigen::Vector2d> pixel_from_view(const Eigen::Vector3d& view) const;

  const LensModel& lens() const { return *lens_; }
  const LensPose& pose() const { return pose_; }
  const Eigen::Vector3d& eye_m() const { return eye_m_; }
  const DomeProfile& profile() const { return profile_; }

 private:
  std::shared_ptr<const LensModel> lens_;
  LensPose pose_;
  Eigen::Matrix3d dome_from_lens_;
  Eigen::Vector3d eye_m_;
  DomeProfile profile_;
};

// Solves lens.ray_from_pixel(p) ∝ ray_lens (a lens-frame direction) for p by
// Newton's method from the ideal lens's pixel of the ray. Nothing if it does
// not converge inside the lens's valid area.
std::optional<Eigen::Vector2d> pixel_from_lens_ray(const LensModel& lens, const Eigen::Vector3d& ray_lens);

}  // namespace dome
