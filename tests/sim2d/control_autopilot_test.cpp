// The autopilots on the whole training track (issue 8): error-free discrete
// commands at a reduced top speed, and the continuous signal at full speed,
// both to the end without a collision.
#include <gtest/gtest.h>

#include "sim2d/study/track_drive.h"

namespace dome::sim::study {
namespace {

struct Track {
  World world = track_world();
  control::Path path = control::plan_path(world);
  control::Path centre{world.centre_line};
  control::ClearanceMap room{world};
};

const Track& track() {
  static const Track t;  // built once for the tests of this file
  return t;
}

TEST(Autopilot, DiscreteCommandsAtHalfSpeedCompleteTheTrackWithoutCollision) {
  DriveOptions o;
  o.discrete = true;
  o.autopilot.speed_scale = 0.5;
  o.bci = {0, 0, 1.0, 1};  // error-free, no delay, one command a second at most
  const DriveResult r = drive_path(track().world, track().path, track().centre, track().room, thesis_chair(), o);
  EXPECT_TRUE(r.completed) << "stopped at " << r.progress_m << " of " << r.path_length_m << " m";
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GT(r.progress_m, r.path_length_m - 1.6);
  // Between two and three FORWARDs at half speed (0.42 and 0.63 m/s): the
  // time must lie between the path over those speeds.
  const double v50 = 0.5 * 0.5 * 10.4167 * 0.16, v75 = 1.5 * v50;
  EXPECT_GT(r.time_s, r.path_length_m / v75);
  EXPECT_LT(r.time_s, 1.2 * r.path_length_m / v50);
  EXPECT_LT(r.mean_centre_distance_m, 0.2);
  EXPECT_GT(r.commands, 50u);
  EXPECT_EQ(r.corrupted, 0u);
}

TEST(Autopilot, ContinuousSignalAtFullSpeedCompletesTheTrackWithoutCollision) {
  DriveOptions o;
  o.discrete = false;
  o.autopilot.speed_scale = 1.0;
  const DriveResult r = drive_path(track().world, track().path, track().centre, track().room, thesis_chair(), o);
  EXPECT_TRUE(r.completed) << "stopped at " << r.progress_m << " of " << r.path_length_m << " m";
  EXPECT_EQ(r.collisions, 0u);
  // Full speed on the straights (1.67 m/s), slower in the U-turns: well under the half-speed time.
  EXPECT_LT(r.time_s, r.path_length_m / 1.0);
  EXPECT_GT(r.time_s, r.path_length_m / 1.67);
  EXPECT_LT(r.mean_centre_distance_m, 0.2);
}

TEST(Autopilot, AlwaysWrongCommandsDoNotComplete) {
  DriveOptions o;
  o.discrete = true;
  o.autopilot.speed_scale = 0.5;
  o.bci = {1.0, 0, 1.0, 1};
  o.timeout_s = 120;
  const DriveResult r = drive_path(track().world, track().path, track().centre, track().room, thesis_chair(), o);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.corrupted, r.commands);
  EXPECT_LT(r.progress_m, 0.5 * r.path_length_m);
}

}  // namespace
}  // namespace dome::sim::study
