#include "projection/ideal_lens.h"

#include <gtest/gtest.h>

#include <random>

#include "projection/angles.h"
#include "projection/core/error.h"
#include "projection/lens_pose.h"
#include "projection/sphere.h"

namespace dome {
namespace {

TEST(IdealLens, CentreIsTheOpticalAxis) {
  const FrameGeometry frame;
  const Eigen::Vector3d r = ray_from_pixel(frame, {512, 512});
  EXPECT_NEAR((r - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-15);
  EXPECT_NEAR((pixel_from_ray(frame, {0, 0, -3}) - Eigen::Vector2d(512, 512)).norm(), 0, 1e-12);
}

TEST(IdealLens, CircleEdgeIsNinetyDegrees) {
  const FrameGeometry frame;
  // Top of the circle (y = 0): straight up. Right edge: straight right.
  EXPECT_NEAR((ray_from_pixel(frame, {512, 0}) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((ray_from_pixel(frame, {1024, 512}) - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-15);
  // Half way to the edge: 45 degrees (equidistant).
  EXPECT_NEAR(projection_angle(ray_from_pixel(frame, {512 + 256, 512})), kPi / 4, 1e-15);
}

TEST(IdealLens, ThesisEquation41) {
  // sin(delta) = sin(alpha) sin(beta); sin(gamma) = sin(alpha) cos(beta) / cos(delta).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(0, kHalfPi), b(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const double alpha = a(rng), beta = b(rng);
    const Eigen::Vector2d uv = (alpha / kHalfPi) * Eigen::Vector2d(std::cos(beta), std::sin(beta));
    const AzimuthElevation ae = azel_from_direction(ray_from_normalised(uv));
    EXPECT_NEAR(std::sin(ae.elevation), std::sin(alpha) * std::sin(beta), 1e-14);
    EXPECT_NEAR(std::sin(ae.azimuth), std::sin(alpha) * std::cos(beta) / std::cos(ae.elevation), 1e-12);
  }
}

TEST(IdealLens, RoundTripsBothWays) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-1, 1);
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Vector2d uv(c(rng), c(rng));
    if (uv.norm() > 1.9) continue;
    worst = std::max(worst, (normalised_from_ray(ray_from_normalised(uv)) - uv).norm());
  }
  EXPECT_LT(worst * 512, 1e-10);
  // Tiny offsets from the axis keep their precision.
  const Eigen::Vector2d tiny(1e-13, -2e-13);
  EXPECT_NEAR((normalised_from_ray(ray_from_normalised(tiny)) - tiny).norm(), 0, 1e-25);
}

TEST(Angles, AzimuthElevationConvention) {
  // Forward is -z, azimuth positive to the right, elevation positive up.
  EXPECT_NEAR(azel_from_direction({0, 0, -1}).azimuth, 0, 1e-15);
  EXPECT_NEAR(azel_from_direction({1, 0, 0}).azimuth, kHalfPi, 1e-15);
  EXPECT_NEAR(azel_from_direction({0, 1, 0}).elevation, kHalfPi, 1e-15);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> az(-3, 3), el(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const double a = az(rng), e = el(rng);
    const AzimuthElevation back = azel_from_direction(direction_from_azel(a, e));
    EXPECT_NEAR(back.azimuth, a, 1e-12);
    EXPECT_NEAR(back.elevation, e, 1e-12);
  }
}

TEST(Sphere, RayExitFromInside) {
  const Eigen::Vector3d o(0.1, 0.4, -0.3);
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const auto t = ray_sphere_exit(o, d, 1.0);
    ASSERT_TRUE(t.has_value());
    EXPECT_GT(*t, 0);
    EXPECT_NEAR((o + *t * d).norm(), 1.0, 1e-14);
    EXPECT_EQ(*t, ray_sphere_exit_inside(o, d, 1.0));
  }
  // From outside, pointing away: no hit.
  EXPECT_FALSE(ray_sphere_exit({0, 0, 2}, {0, 0, 1}, 1.0).has_value());
  EXPECT_FALSE(ray_sphere_exit({0, 2, 2}, {0, 0, -1}, 1.0).has_value());
}

TEST(LensPose, PitchRaisesTheAxisYawTurnsItRight) {
  LensPose pose;
  pose.pitch_rad = 0.2;
  const Eigen::Vector3d axis = pose.dome_from_lens() * Eigen::Vector3d(0, 0, -1);
  EXPECT_NEAR(azel_from_direction(axis).elevation, 0.2, 1e-15);
  pose.pitch_rad = 0;
  pose.yaw_rad = 0.1;
  EXPECT_NEAR(azel_from_direction(pose.dome_from_lens() * Eigen::Vector3d(0, 0, -1)).azimuth, 0.1, 1e-15);
  // Roll: counter-clockwise seen from behind the lens moves the image's right
  // edge (+x) up.
  pose.yaw_rad = 0;
  pose.roll_rad = 0.1;
  EXPECT_GT((pose.dome_from_lens() * Eigen::Vector3d(1, 0, 0)).y(), 0);
}

TEST(FrameGeometry, ValidatesAndRoundTrips) {
  FrameGeometry f;
  f.radius_px = -1;
  EXPECT_THROW(f.validate(), InputError);
  f = FrameGeometry{};
  f.width = 0;
  EXPECT_THROW(f.validate(), InputError);
  const FrameGeometry g{2048, 1536, 1024, 1024, 1024};
  const Eigen::Vector2d p(100.25, 1400.5);
  EXPECT_NEAR((g.pixel_from_normalised(g.normalised_from_pixel(p)) - p).norm(), 0, 1e-12);
  EXPECT_TRUE(g.drawable({1024, 1024}));
  EXPECT_FALSE(g.drawable({1024, 1600}));  // below the frame
  EXPECT_FALSE(g.drawable({10, 10}));      // outside the circle
}

TEST(FrameGeometry, CircleSpanningWidthIsTheDefaultLayoutScaled) {
  EXPECT_EQ(FrameGeometry::circle_spanning_width(1024, 768), FrameGeometry{});
  EXPECT_EQ(FrameGeometry::circle_spanning_width(2048, 1536), (FrameGeometry{2048, 1536, 1024, 1024, 1024}));
  const FrameGeometry small = FrameGeometry::circle_spanning_width(257, 192);
  EXPECT_DOUBLE_EQ(small.radius_px, 128.5);
  EXPECT_DOUBLE_EQ(small.centre_y_px, 128.5);  // touches the top edge
}

}  // namespace
}  // namespace dome
