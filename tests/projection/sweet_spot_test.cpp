#include "projection/sweet_spot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "projection/angles.h"
#include "projection/core/error.h"

namespace dome {
namespace {

// Thesis eqs. 4.1, 4.7 and 4.8 in closed form, written in the thesis's
// mirrored axis z' = -z (SPEC §2): EZ' = -EZ, LZ' = -LZ. Returns the
// normalised frame position (u, v) of the feature whose reference position
// is uv0. An independent second algorithm for the vector form.
Eigen::Vector2d closed_form_normalised(const Eigen::Vector2d& uv0, const SweetSpotSettings& s) {
  const double R = 1.0;
  const double ey = s.ey, ez = -s.ez, ly = s.ly, lz = -s.lz;  // primed frame
  // Reference polar coordinates (beta0, alpha0) and eq. 4.1.
  const double alpha0 = uv0.norm() * kHalfPi;
  const double beta0 = std::atan2(uv0.y(), uv0.x());
  const double delta0 = std::asin(std::sin(alpha0) * std::sin(beta0));  // 4.1a
  // 4.1b with the quadrant of the forward-facing frame (z' forward).
  const double gamma0 = std::atan2(std::sin(alpha0) * std::cos(beta0), std::cos(alpha0));
  const double sg = std::sin(gamma0), cg = std::cos(gamma0), td = std::tan(delta0), cd = std::cos(delta0);
  const double sgn = gamma0 > 0 ? 1.0 : -1.0;
  // 4.7a
  const double root = std::sqrt((1.0 / (sg * sg)) * (-(ey * ey + ez * ez - R * R) / (cd * cd) +
                                                     (ez * cg + ey * td) * (ez * cg + ey * td)));
  const double x = -cd * cd * sg * sg * (ez * cg / sg + ey * td / sg - sgn * root);
  const double z = x * cg / sg + ez;  // 4.7b
  const double y = x * td / sg + ey;  // 4.7c
  // 4.8, with atan2 for the quadrants the thesis leaves implicit.
  const double beta = std::atan2(y - ly, x);
  const double alpha = std::atan2(std::hypot(x, y - ly), z - lz);
  const double rho = alpha / kHalfPi;
  return {rho * std::cos(beta), rho * std::sin(beta)};
}

SweetSpotSettings random_settings(std::mt19937& rng, double max_radius) {
  std::uniform_real_distribution<double> c(-max_radius, max_radius);
  while (true) {
    const SweetSpotSettings s{c(rng), c(rng), c(rng), c(rng)};
    if (s.eye().norm() < max_radius && s.lens().norm() < max_radius) return s;
  }
}

// `count` random cases, each a draw of settings (eye and lens within 0.9 m
// of the centre) and then of a pixel of the default frame; `check(settings,
// pixel)` says whether the case counted. Returns how many did.
template <class Check>
int count_random_cases(unsigned seed, int count, Check check) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> px(0, 1024), py(0, 768);
  int counted = 0;
  for (int i = 0; i < count; ++i) {
    const SweetSpotSettings s = random_settings(rng, 0.9);
    const Eigen::Vector2d p0(px(rng), py(rng));
    if (check(s, p0)) ++counted;
  }
  return counted;
}

TEST(SweetSpot, VectorFormMatchesThesisClosedForm) {
  const FrameGeometry frame;
  double worst_px = 0;
  const int compared =
      count_random_cases(20110601, 20000, [&](const SweetSpotSettings& s, const Eigen::Vector2d& p0) {
        const SweetSpotMap map(frame, s);
        const Eigen::Vector2d uv0 = frame.normalised_from_pixel(p0);
        if (uv0.norm() > 1.0 || std::abs(uv0.x()) < 1e-3) return false;  // generic angles: gamma0 != 0
        const MappedPixel vec = map.frame_from_reference(p0);
        const Eigen::Vector2d closed = frame.pixel_from_normalised(closed_form_normalised(uv0, s));
        // Beyond ~170 degrees from the axis both forms lose digits to the
        // projection itself, not to the model; such features are never drawn.
        if (projection_angle(ray_from_normalised(frame.normalised_from_pixel(vec.pixel))) > 2.9) return false;
        worst_px = std::max(worst_px, (vec.pixel - closed).norm());
        return true;
      });
  EXPECT_GE(compared, 10000);
  EXPECT_LT(worst_px, 1e-9) << "largest difference between vector and closed form, px";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst_px);
  RecordProperty("closed_form_worst_px", buf);
}

TEST(SweetSpot, RoundTripInverseOfForwardIsIdentity) {
  const FrameGeometry frame;
  double worst = 0;
  const int checked =
      count_random_cases(42, 20000, [&](const SweetSpotSettings& s, const Eigen::Vector2d& p0) {
        const SweetSpotMap map(frame, s);
        const MappedPixel f = map.frame_from_reference(p0);
        if (!f.visible) return false;
        const MappedPixel back = map.reference_from_frame(f.pixel);
        EXPECT_TRUE(back.visible);
        worst = std::max(worst, (back.pixel - p0).norm());
        return true;
      });
  EXPECT_GE(checked, 5000);
  EXPECT_LT(worst, 1e-9);
}

TEST(SweetSpot, AllZeroSettingsAreTheIdentity) {
  const SweetSpotMap map(FrameGeometry{}, SweetSpotSettings{});
  for (double x = 0.5; x < 1024; x += 37.3) {
    for (double y = 0.5; y < 768; y += 29.1) {
      const Eigen::Vector2d p(x, y);
      const MappedPixel f = map.frame_from_reference(p);
      EXPECT_NEAR((f.pixel - p).norm(), 0.0, 1e-9);
      EXPECT_EQ(f.visible, FrameGeometry{}.drawable(p));
    }
  }
}

// Thesis Figs. 4.5-4.8: raising EY moves marks up, raising EZ moves them
// outwards, raising LY moves them down, raising LZ moves them inwards.
// Checked for every point of a grid inside 0.9 of the circle.
enum class Motion { kUp, kDown, kOutwards, kInwards };

void expect_motion(const SweetSpotSettings& moved, Motion motion) {
  const FrameGeometry frame;
  const SweetSpotMap base(frame, SweetSpotSettings{});
  const SweetSpotMap map(frame, moved);
  int n = 0;
  for (double u = -0.9; u <= 0.9; u += 0.05) {
    for (double v = -0.9; v <= 0.9; v += 0.05) {
      const Eigen::Vector2d uv0(u, v);
      if (uv0.norm() > 0.9 || uv0.norm() < 0.05) continue;
      const Eigen::Vector2d p0 = frame.pixel_from_normalised(uv0);
      const Eigen::Vector2d uv = frame.normalised_from_pixel(map.frame_from_reference(p0).pixel);
      const Eigen::Vector2d uv_base = frame.normalised_from_pixel(base.frame_from_reference(p0).pixel);
      switch (motion) {
        case Motion::kUp:
          EXPECT_GT(uv.y(), uv_base.y()) << u << "," << v;
          break;
        case Motion::kDown:
          EXPECT_LT(uv.y(), uv_base.y()) << u << "," << v;
          break;
        case Motion::kOutwards:
          EXPECT_GT(uv.norm(), uv_base.norm()) << u << "," << v;
          break;
        case Motion::kInwards:
          EXPECT_LT(uv.norm(), uv_base.norm()) << u << "," << v;
          break;
      }
      ++n;
    }
  }
  EXPECT_GT(n, 1000);
}

TEST(SweetSpot, RaisingEyMovesMarksUp) { expect_motion({0.1, 0, 0, 0}, Motion::kUp); }
TEST(SweetSpot, RaisingEzMovesMarksOutwards) { expect_motion({0, 0.1, 0, 0}, Motion::kOutwards); }
TEST(SweetSpot, RaisingLyMovesMarksDown) { expect_motion({0, 0, 0.1, 0}, Motion::kDown); }
TEST(SweetSpot, RaisingLzMovesMarksInwards) { expect_motion({0, 0, 0, 0.1}, Motion::kInwards); }

TEST(SweetSpot, ForwardVisibilityFollowsTheRules) {
  const FrameGeometry frame;
  const SweetSpotMap map(frame, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  // A reference pixel outside the image circle is never drawn.
  EXPECT_FALSE(map.frame_from_reference({5, 5}).visible);
  // The centre is drawn and stays inside the frame.
  EXPECT_TRUE(map.frame_from_reference({512, 512}).visible);
  // Features near the bottom of the reference circle leave the frame once
  // the eye is raised (the frame is cut 256 px below the centre).
  EXPECT_FALSE(map.frame_from_reference({512, 1000}).visible);
}

TEST(SweetSpot, ViewDirectionIsFromTheEye) {
  const FrameGeometry frame;
  const SweetSpotSettings s{0.2, 0.3, -0.1, -0.4};
  const SweetSpotMap map(frame, s);
  const Eigen::Vector2d p(700, 300);
  const Eigen::Vector3d view = map.view_from_frame(p);
  const Eigen::Vector3d on_sphere = s.eye() + view;
  EXPECT_NEAR(on_sphere.norm(), 1.0, 1e-12);
  EXPECT_NEAR(angle_between(on_sphere - s.lens(), ray_from_pixel(frame, p)), 0.0, 1e-12);
}

TEST(SweetSpotSettings, ParseAndValidate) {
  const auto s = SweetSpotSettings::parse("0.43,-0.28,0,-0.6");
  EXPECT_DOUBLE_EQ(s.ey, 0.43);
  EXPECT_DOUBLE_EQ(s.lz, -0.6);
  EXPECT_THROW(SweetSpotSettings::parse("0.43,-0.28,0"), InputError);
  EXPECT_THROW(SweetSpotSettings::parse("0.43,-0.28,0,-0.6,1"), InputError);
  EXPECT_THROW(SweetSpotSettings::parse("0.43,x,0,0"), InputError);
  EXPECT_THROW(SweetSpotSettings::parse("nan,0,0,0"), InputError);
  EXPECT_THROW(SweetSpotSettings::parse("inf,0,0,0"), InputError);
  EXPECT_THROW(SweetSpotSettings::parse("0.8,0.6,0,0"), InputError);     // |E| = 1
  EXPECT_THROW(SweetSpotSettings::parse("0,0,0.1,-0.999"), InputError);  // |L| >= 1
  EXPECT_NO_THROW(SweetSpotSettings::parse("0.7,0.7,0,0"));              // |E| = 0.99
  try {
    SweetSpotSettings::parse("0,0,0.6,0.8");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lens"), std::string::npos) << e.what();
  }
  EXPECT_EQ(SweetSpotSettings::parse(s.to_string()).ez, s.ez);
  // Shortest digits that round-trip: what frame and file names show.
  EXPECT_EQ((SweetSpotSettings{0, 0, 0, 0.4}).to_string(), "0,0,0,0.4");
  EXPECT_EQ((SweetSpotSettings{0.43, -0.28, 0, -0.1 * 3}).to_string(), "0.43,-0.28,0,-0.30000000000000004");
  const SweetSpotSettings odd{1.0 / 3.0, -2.0 / 7.0, 1e-5, -0.0};
  const SweetSpotSettings back = SweetSpotSettings::parse(odd.to_string());
  EXPECT_EQ(back.ey, odd.ey);
  EXPECT_EQ(back.ez, odd.ez);
  EXPECT_EQ(back.ly, odd.ly);
}

}  // namespace
}  // namespace dome
