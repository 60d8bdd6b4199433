#include "projection/exact_view_map.h"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "projection/core/error.h"
#include "projection/ideal_lens.h"
#include "projection/sphere.h"

namespace dome {

ExactViewMap::ExactViewMap(std::shared_ptr<const LensModel> lens, const LensPose& pose,
                           const Eigen::Vector3d& eye_m, const DomeProfile& profile)
    : lens_(std::move(lens)),
      pose_(pose),
      dome_from_lens_(pose.dome_from_lens()),
      eye_m_(eye_m),
      profile_(profile) {
  if (!lens_) throw std::invalid_argument("ExactViewMap: no lens model");
  if (!(eye_m_.norm() < profile_.radius_m)) {
    throw InputError(
        "", 0, "eye",
        "the eye must be inside the dome's sphere: |E| = " + std::to_string(eye_m_.norm()) + " m");
  }
  if (!(pose_.position_m.norm() < profile_.radius_m)) {
    throw InputError(
        "", 0, "lens",
        "the lens must be inside the dome's sphere: |L| = " + std::to_string(pose_.position_m.norm()) + " m");
  }
  if (!(eye_m_.z() > pose_.position_m.z())) {
    throw InputError("", 0, "eye",
                     "the eye must sit behind the lens (eye z " + std::to_string(eye_m_.z()) +
                         " m <= lens z " + std::to_string(pose_.position_m.z()) + " m)");
  }
}

std::optional<Eigen::Vector2d> ExactViewMap::pixel_from_view(const Eigen::Vector3d& view) const {
  const Eigen::Vector3d v = view.normalized();
  const Eigen::Vector3d point = eye_m_ + ray_sphere_exit_inside(eye_m_, v, profile_.radius_m) * v;
  if (!profile_.on_screen(point)) return std::nullopt;
  const Eigen::Vector3d ray_lens = dome_from_lens_.transpose() * (point - pose_.position_m);
  const auto p = pixel_from_lens_ray(*lens_, ray_lens);
  if (!p || !lens_->frame().in_frame(*p)) return std::nullopt;
  return p;
}

std::optional<Eigen::Vector2d> pixel_from_lens_ray(const LensModel& lens, const Eigen::Vector3d& ray_lens) {
  const FrameGeometry& frame = lens.frame();
  // Work in ideal-equivalent normalised coordinates (SPEC §4's (a, b)), in
  // which a good lens is close to the identity.
  const Eigen::Vector2d target = normalised_from_ray(ray_lens);
  Eigen::Vector2d p = frame.pixel_from_normalised(target);
  const auto residual = [&](const Eigen::Vector2d& q) -> std::optional<Eigen::Vector2d> {
    const auto r = lens.ray_from_pixel(q);
    if (!r) return std::nullopt;
    return Eigen::Vector2d(normalised_from_ray(*r) - target);
  };
  const double h = 1e-3;  // px: finite-difference step
  for (int iter = 0; iter < 30; ++iter) {
    const auto g = residual(p);
    if (!g) return std::nullopt;
    const auto gx = residual(p + Eigen::Vector2d(h, 0));
    const auto gy = residual(p + Eigen::Vector2d(0, h));
    if (!gx || !gy) {
      // At the edge of the valid area: a backward difference.
      const auto bx = residual(p - Eigen::Vector2d(h, 0));
      const auto by = residual(p - Eigen::Vector2d(0, h));
      if (!bx || !by) return std::nullopt;
      Eigen::Matrix2d j;
      j.col(0) = (*g - *bx) / h;
      j.col(1) = (*g - *by) / h;
      p -= j.inverse() * *g;
    } else {
      Eigen::Matrix2d j;
      j.col(0) = (*gx - *g) / h;
      j.col(1) = (*gy - *g) / h;
      const Eigen::Vector2d step = j.inverse() * *g;
      p -= step;
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return std::nullopt;
      if (step.norm() < 1e-9) break;
    }
  }
  const auto g = residual(p);
  // Converged: the ray is the target to 1e-12 in normalised units (~1e-9 px).
  if (!g || g->norm() > 1e-11) return std::nullopt;
  return p;
}

}  // namespace dome
