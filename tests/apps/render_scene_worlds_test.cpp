// The worlds the programs know by name: the SPEC §5 corridor comes from
// calib's corridor, and agrees with the committed world file.
#include <gtest/gtest.h>

#include "apps/render/scene_worlds.h"
#include "calib/corridor.h"
#include "projection/core/error.h"

namespace dome::render {
namespace {

TEST(SceneWorlds, TheCorridorWorldIsCalibsCorridor) {
  const dome::CorridorScene c = dome::make_corridor_scene();
  const sim::World w = corridor_world(c);
  EXPECT_EQ(w.max.x, c.options.length_m);  // SPEC §5: 12.064 m
  EXPECT_EQ(w.max.y, c.options.width_m);   // 3.064 m
  EXPECT_EQ(w.max.x, 12.064);
  EXPECT_EQ(w.start().x, c.options.camera_from_near_end_m);  // 2 m from the near end
  EXPECT_EQ(w.start().y, c.options.width_m / 2);
  // Another corridor: the world follows it.
  dome::CorridorOptions longer;
  longer.length_m = 20;
  EXPECT_EQ(corridor_world(dome::make_corridor_scene(longer)).max.x, 20);
}

TEST(SceneWorlds, TheCommittedCorridorFileMatchesIt) {
  const sim::World file =
      sim::read_world_file(std::string(DOME_SOURCE_DIR) + "/testdata/worlds/corridor.json");
  const sim::World built = corridor_world();
  EXPECT_EQ(sim::to_json(file), sim::to_json(built));
}

TEST(SceneWorlds, LoadsEveryNameAndRejectsOthers) {
  for (const std::string& name : world_names()) EXPECT_EQ(load_world(name).name, name);
  EXPECT_EQ(world_names().size(), 3u);
  try {
    load_world("moon");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "world");
    EXPECT_NE(std::string(e.what()).find("hall, track, corridor"), std::string::npos);
  }
}

}  // namespace
}  // namespace dome::render
