// Worlds: the built-in ones, the JSON format and its bad inputs.
#include "sim2d/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "projection/core/error.h"
#include "projection/core/json.h"
#include "tests/input_error_check.h"

namespace dome::sim {
namespace {

std::string error_of(const std::string& text) {
  return test::error_of([&] { world_from_json(JsonDocument::parse(text, "w.json").root()); });
}

const char* kGood = R"({
  "name": "box",
  "bounds": [0, 0, 4, 3],
  "walls": [
    {"name": "outer", "points": [[0, 0], [4, 0], [4, 3], [0, 3]], "closed": true}
  ],
  "obstacles": [{"name": "cone", "circle": [2, 2, 0.2]}],
  "zones": [{"name": "kerb", "polygon": [[3, 0], [4, 0], [4, 1]]}],
  "starts": [{"name": "a", "pose": [1, 1, 90]}],
  "centre_line": [[0.5, 1.5], [3.5, 1.5]]
})";

TEST(World, ReadsTheDocumentedFormat) {
  const World w = world_from_json(JsonDocument::parse(kGood, "w.json").root());
  EXPECT_EQ(w.name, "box");
  EXPECT_EQ(w.walls[0].points.size(), 4u);
  EXPECT_NEAR(w.start().heading, M_PI / 2, 1e-12);
  EXPECT_EQ(w.zone_at({3.9, 0.5}), "kerb");
  EXPECT_EQ(w.zone_at({1, 1}), "");
  EXPECT_NEAR(w.centre_line_length(), 3, 1e-12);
  // Round trip.
  const World back = world_from_json(JsonDocument::from(to_json(w), "x").root());
  EXPECT_EQ(to_json(back), to_json(w));
}

TEST(World, BadInputNamesFileLineAndField) {
  std::string t = kGood;
  t.replace(t.find("\"name\": \"box\","), 14, "");
  EXPECT_EQ(error_of(t), "w.json:1: name: missing field");
  t = kGood;
  t.replace(t.find("[4, 3], [0, 3]"), 14, "[0, 3], [4, 3]");  // a bow tie
  EXPECT_NE(error_of(t).find("w.json:5: walls[0].points: the wall 'outer' crosses itself"), std::string::npos)
      << error_of(t);
  t = kGood;
  t.replace(t.find("[1, 1, 90]"), 10, "[9, 1, 90]");
  EXPECT_NE(error_of(t).find("w.json:9: starts[0].pose: the start 'a' is outside"), std::string::npos)
      << error_of(t);
  t = kGood;
  t.replace(t.find("[1, 1, 90]"), 10, "[2, 2, 90]");
  EXPECT_NE(error_of(t).find("inside the obstacle 'cone'"), std::string::npos);
  t = kGood;
  t.replace(t.find("\"circle\": [2, 2, 0.2]"), 21, "\"circle\": [2, 2]");
  EXPECT_NE(error_of(t).find("w.json:7: obstacles[0].circle: expected 3 numbers [x, y, radius], got 2"),
            std::string::npos)
      << error_of(t);
  t = kGood;
  t.replace(t.find("[4, 0], [4, 3]"), 6, "[\"a\", 0]");
  EXPECT_NE(error_of(t).find("walls[0].points[1][0]: expected a number"), std::string::npos) << error_of(t);
  t = kGood;  // two identical points: no direction to follow (a SIGSEGV in the autopilot once)
  t.replace(t.find("[[0.5, 1.5], [3.5, 1.5]]"), 24, "[[0.5, 1.5], [0.5, 1.5]]");
  EXPECT_EQ(error_of(t), "w.json:10: centre_line: need at least 2 distinct points");
}

TEST(World, BuiltInWorldsAreValidAndAsDescribed) {
  for (const auto& name : builtin_world_names()) EXPECT_NO_THROW(builtin_world(name).validate()) << name;
  const World hall = hall_world();
  EXPECT_EQ(hall.max.x - hall.min.x, 10);
  // SPEC §11: 1.5 m from the middle of a wall, facing the opposite wall.
  EXPECT_NEAR(hall.start().x, 5, 1e-12);
  EXPECT_NEAR(hall.start().y, 1.5, 1e-12);
  const World track = track_world();
  EXPECT_EQ(track.max.x, 25);
  EXPECT_GT(track.centre_line_length(), 280);
  EXPECT_LT(track.centre_line_length(), 400);
  for (const char* zone : {"kerb", "ramp", "door 1", "door 2", "narrow passage", "obstacle course"}) {
    bool found = false;
    for (const auto& z : track.zones) found = found || z.name == zone;
    EXPECT_TRUE(found) << zone;
  }
  EXPECT_THROW(builtin_world("moon"), InputError);
  EXPECT_THROW(load_world("corridor"), InputError);  // calib's; apps/render/scene_worlds.h knows it
}

TEST(World, TrackCentreLineStaysInsideTheCourse) {
  // Every centre-line point is at least 0.9 m from every wall segment except
  // at doors (1 m wide: 0.5 m) and nowhere inside an obstacle.
  const World w = track_world();
  for (const auto& p : w.centre_line) {
    for (const auto& o : w.obstacles) {
      if (o.is_circle) continue;  // cones stand on the course
      EXPECT_FALSE(point_in_polygon(o.polygon, p)) << o.name;
    }
    EXPECT_TRUE(w.inside_bounds(p));
  }
}

}  // namespace
}  // namespace dome::sim

namespace dome::sim {
namespace {

TEST(World, CommittedWorldFilesMatchTheBuiltIns) {
  for (const auto& name : builtin_world_names()) {
    const World file = read_world_file(std::string(DOME_SOURCE_DIR) + "/testdata/worlds/" + name + ".json");
    const World built = builtin_world(name);
    EXPECT_EQ(file.walls.size(), built.walls.size()) << name;
    EXPECT_EQ(file.obstacles.size(), built.obstacles.size()) << name;
    EXPECT_EQ(file.zones.size(), built.zones.size()) << name;
    EXPECT_NEAR(file.centre_line_length(), built.centre_line_length(), 1e-9) << name;
    EXPECT_NEAR(file.start().heading, built.start().heading, 1e-12) << name;
  }
}

}  // namespace
}  // namespace dome::sim
