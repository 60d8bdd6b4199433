// Exact mode (SPEC §7b): with the ideal untilted lens it is SPIClops mode at
// the geometric settings; its inverse undoes it for a defective, pitched
// lens; off-screen and uncalibrated pixels are background.
#include "projection/exact_view_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "projection/angles.h"
#include "projection/core/error.h"

namespace dome {
namespace {

// Compressed, shifted, rolled; no ray beyond rho = 0.9.
class DefectiveLens final : public LensModel {
 public:
  const FrameGeometry& frame() const override { return frame_; }
  std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const override {
    const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
    if (uv.norm() > 0.9) return std::nullopt;
    const double c = std::cos(0.02), s = std::sin(0.02), k = 0.92 * (1 - 0.05 * uv.squaredNorm());
    return ray_from_normalised({k * (c * uv.x() - s * uv.y()), k * (s * uv.x() + c * uv.y()) - 0.03});
  }

 private:
  FrameGeometry frame_;
};

const Eigen::Vector3d kEye(0.0, 0.63, -0.146);

TEST(ExactViewMap, IdealLensIsSpiclopsAtGeometricSettings) {
  DomeProfile profile;
  profile.rim_distance_m = 0.05;  // most of the sphere is screen: compare almost everywhere
  LensPose pose;
  pose.position_m = {0.0, -0.079, -0.446};
  const ExactViewMap exact(std::make_shared<IdealLensModel>(FrameGeometry{}), pose, kEye, profile);
  const SweetSpotViewMap spiclops(FrameGeometry{}, {kEye.y(), kEye.z(), -0.079, -0.446});
  int compared = 0;
  for (int y = 4; y < 768; y += 37) {
    for (int x = 3; x < 1024; x += 41) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const auto a = exact.view_from_pixel(p);
      const auto b = spiclops.view_from_pixel(p);
      if (!a) continue;
      ASSERT_TRUE(b);
      EXPECT_LT(angle_between(*a, *b), 1e-12);
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

TEST(ExactViewMap, InverseUndoesForwardForAPitchedDefectiveLens) {
  const DomeProfile profile;
  LensPose pose;
  pose.position_m = {0.0, -0.08, -0.45};
  pose.pitch_rad = 0.1;
  pose.roll_rad = 0.017;
  const ExactViewMap exact(std::make_shared<DefectiveLens>(), pose, kEye, profile);
  int inverted = 0;
  for (int y = 10; y < 768; y += 53) {
    for (int x = 10; x < 1024; x += 61) {
      const Eigen::Vector2d p(x, y);
      const auto v = exact.view_from_pixel(p);
      if (!v) continue;
      const auto back = exact.pixel_from_view(*v);
      ASSERT_TRUE(back) << p.transpose();
      EXPECT_LT((*back - p).norm(), 1e-6) << p.transpose();
      ++inverted;
    }
  }
  EXPECT_GT(inverted, 50);
}

TEST(ExactViewMap, OffScreenAndUncalibratedPixelsAreBackground) {
  const DomeProfile profile;  // rim plane z = -0.55
  LensPose pose;
  pose.position_m = {0.0, -0.08, -0.25};  // far enough back that the widest rays miss the screen
  const ExactViewMap exact(std::make_shared<DefectiveLens>(), pose, kEye, profile);
  int background = 0, shown = 0;
  for (int y = 0; y < 768; y += 16) {
    for (int x = 0; x < 1024; x += 16) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const auto point = exact.dome_point_from_pixel(p);
      const Eigen::Vector2d uv = FrameGeometry{}.normalised_from_pixel(p);
      if (uv.norm() > 0.9) {
        EXPECT_FALSE(point);  // outside the lens's valid area
        continue;
      }
      // Independent check: where does this ray meet the sphere?
      const auto ray = DefectiveLens().ray_from_pixel(p);
      const Eigen::Vector3d d = pose.dome_from_lens() * *ray;
      const double b = pose.position_m.dot(d), c = pose.position_m.squaredNorm() - 1.0;
      const Eigen::Vector3d hit = pose.position_m + (-b + std::sqrt(b * b - c)) * d;
      EXPECT_EQ(point.has_value(), hit.z() <= -0.55) << p.transpose();
      if (point) {
        EXPECT_LT((*point - hit).norm(), 1e-12);
        ++shown;
      } else {
        ++background;
      }
    }
  }
  EXPECT_GT(background, 10);
  EXPECT_GT(shown, 100);
  // A direction that lands behind the rim plane has no pixel.
  EXPECT_FALSE(exact.pixel_from_view(Eigen::Vector3d(0.0, 1.0, 0.2)));
}

TEST(ExactViewMap, EyeAheadOfTheLensIsBadInput) {
  LensPose pose;
  pose.position_m = {0.0, -0.08, -0.45};
  EXPECT_THROW(
      ExactViewMap(std::make_shared<DefectiveLens>(), pose, Eigen::Vector3d(0, 0.5, -0.5), DomeProfile{}),
      InputError);
}

}  // namespace
}  // namespace dome
