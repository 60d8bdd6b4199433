#pragma once
// A defective lens with a closed form, for tests that must not depend on a
// calibration: angle of view scaled, image shifted, rolled, and no ray
// outside a given radius (a "calibrated area").
#include <cmath>

#include "projection/lens_model.h"

namespace dome::test {

class DefectiveLens final : public LensModel {
 public:
  DefectiveLens(double scale, double shift_v, double roll_rad, double valid_rho = 1.0)
      : scale_(scale), shift_v_(shift_v), roll_(roll_rad), valid_rho_(valid_rho) {}
  const FrameGeometry& frame() const override { return frame_; }
  std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const override {
    const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
    if (uv.norm() > valid_rho_) return std::nullopt;
    const double c = std::cos(roll_), s = std::sin(roll_);
    // Compression growing towards the edge, shift down, roll.
    const double rho = uv.norm();
    const double k = scale_ * (1.0 - 0.04 * rho * rho);
    const Eigen::Vector2d q(k * (c * uv.x() - s * uv.y()), k * (s * uv.x() + c * uv.y()) + shift_v_);
    return ray_from_normalised(q);
  }

 private:
  FrameGeometry frame_;
  double scale_, shift_v_, roll_, valid_rho_;
};

}  // namespace dome::test
