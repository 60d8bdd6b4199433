#pragma once
// From the simulation's planar world (sim2d/world.h) to the renderer's 2.5-D
// scene. sim2d knows outlines and names; heights and looks come from the
// names, as the thesis's track does (section 2.4, Fig. 2.8):
//   wall "...barrier..."        -> 0.9 m red and white barrier
//   wall "door ..."             -> 2.1 m door frame
//   other walls                 -> full-height wall with panels (motion cues)
//   circle obstacle "cone ..."  -> traffic cone (0.5 m)
//   other obstacles             -> 1 m boxes (polygons) or posts (circles)
//   zone "kerb" / "ramp"        -> kerb / ramp markings on the floor
//   centre_line                 -> yellow floor line
// The corridor world becomes the SPEC §5 corridor with its marks.

#include "apps/render/scene.h"
#include "sim2d/world.h"

namespace dome::render {

struct SceneStyle {
  double hall_ceiling_m = 3.0;   // the thesis's 10 x 10 x 3 m hall
  double track_ceiling_m = 4.0;  // the 25 x 25 m track hall (a guess: the thesis gives no height)
  double barrier_m = 0.9;
  double door_m = 2.1;
  double box_m = 1.0;
  double cone_m = 0.5;
};

Scene scene_from_world(const dome::sim::World& world, const SceneStyle& style = {});

}  // namespace dome::render
