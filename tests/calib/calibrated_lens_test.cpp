// The calibrated lens and its dense ray table (calib/calibrated_lens.h).
#include "calib/calibrated_lens.h"

#include <gtest/gtest.h>

#include "calib/grid_frames.h"
#include "projection/angles.h"
#include "testdata/generators/synthetic_survey.h"

namespace dome {
namespace {

TEST(CalibratedLens, RayTableMatchesPointQueries) {
  const FrameGeometry frame;
  const TrueLens truth(frame, TrueLensParams{});
  std::vector<Eigen::Vector2d> px, ab;
  for (int which = 0; which < 2; ++which)
    for (const auto& p : grid_intersections(frame, which)) {
      px.push_back(p);
      ab.push_back(ab_from_ray(*truth.ray_from_pixel(p)));
    }
  const CalibratedLens lens(frame, TrueLensParams{}.parametric, px, ab, 12);
  const RayTable table = lens.ray_table();
  ASSERT_EQ(table.rays.size(), 1024u * 768u);
  int checked = 0;
  for (int j = 3; j < 768; j += 37)
    for (int i = 5; i < 1024; i += 41) {
      const auto r = lens.ray_from_pixel({i + 0.5, j + 0.5});
      ASSERT_EQ(r.has_value(), table.has_ray(i, j)) << i << "," << j;
      if (!r) continue;
      EXPECT_LT(angle_between(*r, table.ray(i, j).cast<double>()), 1e-6);
      // Against the true lens the control points came from: the LWM keeps the bump.
      EXPECT_LT(angle_between(*r, *truth.ray_from_pixel({i + 0.5, j + 0.5})), 1e-3);
      ++checked;
    }
  EXPECT_GT(checked, 200);
  EXPECT_FALSE(table.has_ray(0, 767));  // corner outside the image circle
}

TEST(CalibratedLens, AbRoundTrip) {
  const Eigen::Vector2d ab(0.3, -0.5);
  EXPECT_NEAR((ab_from_ray(ray_from_ab(ab)) - ab).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace dome
