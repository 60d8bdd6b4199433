#pragma once
// The worlds the programs know by name. sim2d builds the hall and the track;
// the corridor of SPEC §5 is calib's (calib/corridor.h, the one place its
// size is written), and here it becomes both a simulation world and a
// renderer scene with its marks, its camera and the chair's own parts.
// Every other world reaches the renderer through scene_from_world
// (sim_scene.h).

#include <string>
#include <vector>

#include "apps/render/scene.h"
#include "apps/render/world_renderer.h"
#include "calib/corridor.h"
#include "sim2d/world.h"

namespace dome::render {

// SPEC §5 corridor, built from calib/corridor.h (the marks' generator) so
// that the two agree by construction: corridor frame (x right, y up, z to
// the near end) -> world (x = -z along the corridor, y = width/2 - x, as in
// sim2d's corridor world, whose y runs from 0 to the width). Marks are white,
// everything else black; broken marks keep their dark bar; the chair is the
// generator's wheelchair boxes.
Scene corridor_scene(const dome::CorridorScene& corridor);
Scene corridor_scene();  // the default calib corridor
// The corridor's camera as a pose: on the centre line, facing +x.
EyePose corridor_camera(const dome::CorridorScene& corridor);
EyePose corridor_camera();
// The generator's wheelchair boxes in the renderer's chair frame.
std::vector<BodyBox> corridor_chair(const dome::CorridorScene& corridor);

// The corridor as a simulation world: its four walls, the camera's place as
// the default start, a centre line 0.5 m short of either end.
dome::sim::World corridor_world(const dome::CorridorScene& corridor);
dome::sim::World corridor_world();  // the default calib corridor

// "hall", "track" (sim2d), "corridor" (above), or a world JSON file; throws
// InputError(field "world") for an unknown name.
dome::sim::World load_world(const std::string& name_or_path);
std::vector<std::string> world_names();

}  // namespace dome::render
