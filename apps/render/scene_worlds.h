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

namespace dome::render {

// SPEC §5 corridor: 12.064 m long (x from 0), 3.064 m wide (y centred on 0)
// and tall, black, with white square marks every 1.5 m on eight lines.
struct CorridorOptions {
  double length_m = 12.064;
  double width_m = 3.064;
  double height_m = 3.064;
  double mark_m = 0.10;         // side of a square mark
  double spacing_m = 1.5;       // between marks along the corridor
  double wall_mark_z_m = 1.2;   // height of the two wall lines
  double first_mark_m = 0.782;  // x of the first column of marks: centred, (12.064 - 7 x 1.5) / 2
};

// A mark's centre in world coordinates (x, y, height) and the line it is on.
struct CorridorMark {
  double x, y, z;
  int line;  // 0 floor centre, 1 ceiling centre, 2/3 walls at 1.2 m (left, right),
             // 4/5 floor edges, 6/7 ceiling edges (left, right)
};

Scene corridor_scene(const CorridorOptions& options = {});
std::vector<CorridorMark> corridor_marks(const CorridorOptions& options = {});
// The §5 camera: 2 m from the x = 0 end, on the centre line, facing +x.
EyePose corridor_camera(double eye_height_m = 1.2);

// The thesis's empty 10 x 10 x 3 m hall (section 2.4), start 1.5 m from the
// middle of one wall facing the opposite wall.
Scene hall_scene();
EyePose hall_start();

// A training track in a 25 x 25 m hall (thesis section 2.4, Fig. 2.8): a
// 2 m wide serpentine between barriers, with a centre line, two 1 m doors,
// a kerb, a ramp and a slalom of cones.
Scene track_scene();
EyePose track_start();

// "hall", "track" or "corridor"; false for another name.
bool builtin_world(const std::string& name, Scene* scene, EyePose* start);

}  // namespace dome::render
