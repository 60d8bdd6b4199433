// The path the autopilot follows: geometry on known shapes, and the planned
// path through the training track keeping the body clear of everything.
#include <gtest/gtest.h>

#include <cmath>

#include "projection/core/error.h"
#include "sim2d/control/path.h"

namespace dome::sim::control {
namespace {

TEST(Path, ArcLengthPointsAndProjection) {
  const Path p({{0, 0}, {4, 0}, {4, 3}});
  EXPECT_DOUBLE_EQ(p.length(), 7);
  EXPECT_DOUBLE_EQ(p.at(5).x, 4);
  EXPECT_DOUBLE_EQ(p.at(5).y, 1);
  EXPECT_DOUBLE_EQ(p.tangent(6).y, 1);
  EXPECT_NEAR(p.project({2, 0.5}), 2, 1e-12);
  EXPECT_NEAR(p.project({5, 2}), 6, 1e-12);
  EXPECT_NEAR(p.lateral({2, 0.5}, 2), 0.5, 1e-12);  // left of travel: positive
  EXPECT_NEAR(p.lateral({5, 2}, 6), -1, 1e-12);     // right of the northbound leg
  // The hint keeps the search local: from s = 1 the point near the end is not found.
  EXPECT_LE(p.project({4.1, 3}, 1, 0.5, 2), 4.0);
  EXPECT_NEAR(p.project({4.1, 3}), 7, 1e-12);
}

TEST(ClearanceMap, MatchesDistancesToAWallAndACircle) {
  World w;
  w.name = "box";
  w.min = {0, 0};
  w.max = {10, 10};
  w.walls = {{"south", {{0, 0}, {10, 0}}, false}};
  Obstacle cone;
  cone.name = "cone";
  cone.centre = {5, 5};
  cone.radius = 0.5;
  w.obstacles = {cone};
  const ClearanceMap m(w, 0.05);
  EXPECT_NEAR(m.at({2, 1.0}), 1.0, 1e-6);
  EXPECT_NEAR(m.at({5, 6.0}), 0.5, 1e-6);
  EXPECT_NEAR(m.at({5, 5.0}), -0.5, 1e-6);
  EXPECT_NEAR(m.at({8, 8}), 1.5, 1e-6);  // capped
  // The body at (2, 1) facing east: its sides are 0.32 m either side.
  EXPECT_NEAR(m.body({2, 1, 0}), 1.0 - 0.32, 0.03);
  EXPECT_NEAR(body_clearance(w, {2, 1, 0}), 1.0 - 0.32, 1e-9);
}

TEST(Path, PlannedTrackPathLeavesTheBodyRoomEverywhere) {
  const World w = track_world();
  const Path path = plan_path(w);
  const Path centre(w.centre_line);
  EXPECT_NEAR(path.length(), centre.length(), 0.02 * centre.length());
  double worst_centre = 1e9, worst_path = 1e9;
  for (double s = 0; s < centre.length() - 1.5; s += 0.25) {
    const Vec2 c = centre.at(s), tc = centre.tangent(s);
    worst_centre = std::min(worst_centre, body_clearance(w, {c.x, c.y, std::atan2(tc.y, tc.x)}));
    const double sp = path.project(c, std::max(0.0, s - 1), 1, 3);
    const Vec2 p = path.at(sp), tp = path.tangent(sp);
    worst_path = std::min(worst_path, body_clearance(w, {p.x, p.y, std::atan2(tp.y, tp.x)}));
  }
  // The centre line runs through the obstacle course; the planned path does not.
  EXPECT_LT(worst_centre, 0);
  EXPECT_GT(worst_path, 0.1);
}

TEST(Path, OfOnePointAnswersWithoutReadingOutsideIt) {
  const Path one({{1, 2}, {1, 2}});  // the duplicate is dropped
  EXPECT_TRUE(one.empty());
  EXPECT_EQ(one.project({5, 5}), 0);
  EXPECT_EQ(one.at(3).x, 1);
  EXPECT_EQ(one.tangent(0).x, 1);
  const Path none;
  EXPECT_EQ(none.project({5, 5}, 1), 0);
  EXPECT_EQ(none.at(1).y, 0);
}

TEST(Path, WorldWithoutCentreLineIsAnInputError) { EXPECT_THROW(plan_path(hall_world()), InputError); }

}  // namespace
}  // namespace dome::sim::control
