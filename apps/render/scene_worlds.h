#pragma once
// Built-in worlds for the renderer. The simulation's worlds (sim2d/, issue 7)
// are the source of truth for the hall and the track once they exist; these
// are the front end's own versions, used until then and for tests, and the
// corridor of SPEC §5, which is a scene only the renderer needs.
//
// To add a world: write a function returning a Scene and a start pose, and
// add its name to builtin_world().

#include <string>
#include <vector>

#include "apps/render/scene.h"
#include "apps/render/world_renderer.h"
#include "calib/corridor.h"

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

// The thesis's empty 10 x 10 x 3 m hall (section 2.4), start 1.5 m from the
// middle of one wall facing the opposite wall.
Scene hall_scene();
EyePose hall_start();

// A training track in a 25 x 25 m hall (thesis section 2.4, Fig. 2.8): a
// 2 m wide serpentine between barriers, with a centre line, two 1 m doors,
// a kerb, a ramp and a slalom of cones.
Scene track_scene();
EyePose track_start();

// "hall", "track" or "corridor"; false for another name. These are the
// renderer's stand-ins; the front end draws sim2d's worlds through
// scene_from_world (sim_scene.h).
bool builtin_world(const std::string& name, Scene* scene, EyePose* start);

}  // namespace dome::render
