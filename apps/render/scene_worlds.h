#pragma once
// The corridor of SPEC §5 as a renderer scene, built from calib/corridor.h
// (the scene the marks generator renders), with its camera and the chair's
// own parts. Every other world comes from sim2d through scene_from_world
// (sim_scene.h): the simulation's worlds are the only copy of the hall and
// the track.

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

}  // namespace dome::render
