#include "calib/calibrated_lens.h"

#include <algorithm>
#include <cmath>

#include "projection/ideal_lens.h"

namespace dome {

Eigen::Vector3d ray_from_ab(const Eigen::Vector2d& ab) { return ray_from_normalised(ab); }
Eigen::Vector2d ab_from_ray(const Eigen::Vector3d& ray) { return normalised_from_ray(ray); }

size_t RayTable::valid_count() const {
  return static_cast<size_t>(std::count(valid.begin(), valid.end(), std::uint8_t{1}));
}

namespace {

std::vector<Eigen::Vector2d> lwm_values(const FrameGeometry& frame, const ParametricLens& base,
                                        const std::vector<Eigen::Vector2d>& pixels,
                                        const std::vector<Eigen::Vector2d>& ab, bool residual) {
  std::vector<Eigen::Vector2d> values(ab);
  if (residual) {
    for (size_t i = 0; i < values.size(); ++i)
      values[i] -= ab_from_ray(base.ray_from_normalised(frame.normalised_from_pixel(pixels[i])));
  }
  return values;
}

std::vector<Eigen::Vector2d> normalised(const FrameGeometry& frame, const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(pixels.size());
  for (const auto& p : pixels) uv.push_back(frame.normalised_from_pixel(p));
  return uv;
}

}  // namespace

CalibratedLens::CalibratedLens(const FrameGeometry& frame, const ParametricLensParams& parametric,
                               const std::vector<Eigen::Vector2d>& control_pixels,
                               const std::vector<Eigen::Vector2d>& control_ab, int n, bool residual_of_parametric)
    : frame_(frame),
      parametric_(frame, parametric),
      control_pixels_(control_pixels),
      control_ab_(control_ab),
      residual_(residual_of_parametric),
      lwm_(normalised(frame, control_pixels),
           lwm_values(frame, parametric_, control_pixels, control_ab, residual_of_parametric), n) {}

std::optional<Eigen::Vector2d> CalibratedLens::ab_from_pixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
  if (uv.squaredNorm() > 1.0) return std::nullopt;
  auto value = lwm_.evaluate(uv);
  if (!value) return std::nullopt;
  if (residual_) *value += ab_from_ray(parametric_.ray_from_normalised(uv));
  return value;
}

std::optional<Eigen::Vector3d> CalibratedLens::ray_from_pixel(const Eigen::Vector2d& pixel) const {
  const auto ab = ab_from_pixel(pixel);
  if (!ab) return std::nullopt;
  return ray_from_ab(*ab);
}

RayTable CalibratedLens::ray_table() const {
  const int w = frame_.width, h = frame_.height;
  const size_t count = static_cast<size_t>(w) * h;
  RayTable table;
  table.frame = frame_;
  table.rays.assign(count, Eigen::Vector3f::Zero());
  table.valid.assign(count, 0);
  // Splat each control point's polynomial over its disc: the same sums as
  // LocalWeightedMean::evaluate, without a tree search per pixel.
  std::vector<double> sum(3 * count, 0.0);
  const double r_px = frame_.radius_px;
  for (const auto& l : lwm_.locals()) {
    const Eigen::Vector2d c = frame_.pixel_from_normalised(l.centre);
    const double reach = l.radius * r_px;
    const int i0 = std::max(0, static_cast<int>(std::floor(c.x() - reach - 0.5)));
    const int i1 = std::min(w - 1, static_cast<int>(std::ceil(c.x() + reach - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor(c.y() - reach - 0.5)));
    const int j1 = std::min(h - 1, static_cast<int>(std::ceil(c.y() + reach - 0.5)));
    const double inv_r = 1.0 / l.radius;
    for (int j = j0; j <= j1; ++j) {
      const double dv = (frame_.centre_y_px - (j + 0.5)) / r_px - l.centre.y();
      double* row = &sum[3 * (static_cast<size_t>(j) * w)];
      for (int i = i0; i <= i1; ++i) {
        const double du = ((i + 0.5) - frame_.centre_x_px) / r_px - l.centre.x();
        const double r = std::sqrt(du * du + dv * dv) * inv_r;
        if (r >= 1.0) continue;
        const double wt = 1.0 - r * r * (3.0 - 2.0 * r);
        const Eigen::Vector2d v = l.coeffs[0] + du * l.coeffs[1] + dv * l.coeffs[2] + (du * du) * l.coeffs[3] +
                                  (du * dv) * l.coeffs[4] + (dv * dv) * l.coeffs[5];
        double* s = row + 3 * i;
        s[0] += wt * v.x();
        s[1] += wt * v.y();
        s[2] += wt;
      }
    }
  }
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const size_t k = static_cast<size_t>(j) * w + i;
      const double* s = &sum[3 * k];
      if (!(s[2] > 0.0)) continue;
      const Eigen::Vector2d uv = frame_.normalised_from_pixel({i + 0.5, j + 0.5});
      if (uv.squaredNorm() > 1.0) continue;
      Eigen::Vector2d ab(s[0] / s[2], s[1] / s[2]);
      if (residual_) ab += ab_from_ray(parametric_.ray_from_normalised(uv));
      table.rays[k] = ray_from_ab(ab).cast<float>();
      table.valid[k] = 1;
    }
  }
  return table;
}

}  // namespace dome
