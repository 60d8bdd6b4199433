#include "apps/render/scene_worlds.h"

#include <cmath>

namespace dome::render {
namespace {

Wall wall(double ax, double ay, double bx, double by, double h, Bgr c, WallPattern p, std::string name) {
  Wall w;
  w.a = {ax, ay};
  w.b = {bx, by};
  w.height_m = h;
  w.colour = c;
  w.pattern = p;
  w.name = std::move(name);
  return w;
}

FlatShape square(double x, double y, double half_x, double half_y) {
  FlatShape s;
  s.polygon = {{x - half_x, y - half_y}, {x + half_x, y - half_y}, {x + half_x, y + half_y}, {x - half_x, y + half_y}};
  return s;
}

}  // namespace

std::vector<CorridorMark> corridor_marks(const CorridorOptions& o) {
  std::vector<CorridorMark> marks;
  const double w = o.width_m / 2;
  for (int k = 0;; ++k) {
    const double x = o.first_mark_m + k * o.spacing_m;
    if (x > o.length_m - o.mark_m / 2) break;
    // Left is +y (the camera faces +x).
    marks.push_back({x, 0, 0, 0});
    marks.push_back({x, 0, o.height_m, 1});
    marks.push_back({x, w, o.wall_mark_z_m, 2});
    marks.push_back({x, -w, o.wall_mark_z_m, 3});
    marks.push_back({x, w, 0, 4});
    marks.push_back({x, -w, 0, 5});
    marks.push_back({x, w, o.height_m, 6});
    marks.push_back({x, -w, o.height_m, 7});
  }
  return marks;
}

Scene corridor_scene(const CorridorOptions& o) {
  Scene s;
  s.name = "corridor";
  const double w = o.width_m / 2, h = o.height_m, m = o.mark_m / 2;
  s.min = {-0.01, -w - 0.01};
  s.max = {o.length_m + 0.01, w + 0.01};
  s.texel_m = 0.005;  // marks 20 texels across: centroids far below a pixel
  s.floor_tiles = false;
  s.floor_colour = s.floor_outside = rgb(0, 0, 0);
  s.ceiling_m = h;
  s.ceiling_panels = false;
  s.ceiling_colour = rgb(0, 0, 0);
  const Bgr black = rgb(0, 0, 0);
  Wall left = wall(0, w, o.length_m, w, h, black, WallPattern::kPlain, "wall_left");
  Wall right = wall(0, -w, o.length_m, -w, h, black, WallPattern::kPlain, "wall_right");
  for (const CorridorMark& k : corridor_marks(o)) {
    switch (k.line) {
      case 0: s.floor_marks.push_back(square(k.x, 0, m, m)); break;
      case 1: s.ceiling_marks.push_back(square(k.x, 0, m, m)); break;
      case 2: left.decals.push_back({k.x, k.z, o.mark_m, o.mark_m}); break;
      case 3: right.decals.push_back({k.x, k.z, o.mark_m, o.mark_m}); break;
      // An edge mark is folded over the edge: half on the floor or ceiling,
      // half on the wall, so its centre is on the edge itself.
      case 4: s.floor_marks.push_back(square(k.x, w - m / 2, m, m / 2)); left.decals.push_back({k.x, m / 2, 2 * m, m}); break;
      case 5: s.floor_marks.push_back(square(k.x, -w + m / 2, m, m / 2)); right.decals.push_back({k.x, m / 2, 2 * m, m}); break;
      case 6: s.ceiling_marks.push_back(square(k.x, w - m / 2, m, m / 2)); left.decals.push_back({k.x, h - m / 2, 2 * m, m}); break;
      case 7: s.ceiling_marks.push_back(square(k.x, -w + m / 2, m, m / 2)); right.decals.push_back({k.x, h - m / 2, 2 * m, m}); break;
      default: break;
    }
  }
  s.walls.push_back(left);
  s.walls.push_back(right);
  s.walls.push_back(wall(0, -w, 0, w, h, black, WallPattern::kPlain, "wall_near"));
  s.walls.push_back(wall(o.length_m, -w, o.length_m, w, h, black, WallPattern::kPlain, "wall_far"));
  return s;
}

EyePose corridor_camera(double eye_height_m) { return {2.0, 0.0, 0.0, eye_height_m}; }

Scene hall_scene() {
  Scene s;
  s.name = "hall";
  s.min = {-0.5, -0.5};
  s.max = {10.5, 10.5};
  s.ceiling_m = 3.0;
  const Bgr c = rgb(205, 200, 190);
  s.walls.push_back(wall(0, 0, 10, 0, 3, c, WallPattern::kPanels, "wall_south"));
  s.walls.push_back(wall(10, 0, 10, 10, 3, c, WallPattern::kPanels, "wall_east"));
  s.walls.push_back(wall(10, 10, 0, 10, 3, c, WallPattern::kPanels, "wall_north"));
  s.walls.push_back(wall(0, 10, 0, 0, 3, c, WallPattern::kPanels, "wall_west"));
  return s;
}

EyePose hall_start() { return {5.0, 1.5, M_PI / 2, 1.2}; }

Scene track_scene() {
  Scene s;
  s.name = "track";
  s.min = {-0.5, -0.5};
  s.max = {25.5, 25.5};
  s.ceiling_m = 4.0;
  const Bgr hall = rgb(205, 200, 190);
  s.walls.push_back(wall(0, 0, 25, 0, 4, hall, WallPattern::kPanels, "hall_south"));
  s.walls.push_back(wall(25, 0, 25, 25, 4, hall, WallPattern::kPanels, "hall_east"));
  s.walls.push_back(wall(25, 25, 0, 25, 4, hall, WallPattern::kPanels, "hall_north"));
  s.walls.push_back(wall(0, 25, 0, 0, 4, hall, WallPattern::kPanels, "hall_west"));
  // Lanes 2 m wide centred on y = 1.5 + 2k, joined alternately at the ends:
  // barriers 0.9 m high at y = 2.5 + 2k, open 2 m at one end.
  constexpr int kLanes = 10;
  for (int k = 0; k + 1 < kLanes; ++k) {
    const double y = 2.5 + 2 * k;
    const bool open_east = k % 2 == 0;
    const double x0 = open_east ? 1.0 : 3.0, x1 = open_east ? 22.0 : 24.0;
    s.walls.push_back(wall(x0, y, x1, y, 0.9, rgb(215, 35, 30), WallPattern::kHazard, "barrier_" + std::to_string(k)));
  }
  s.walls.push_back(wall(1, 0.5, 24, 0.5, 0.9, rgb(215, 35, 30), WallPattern::kHazard, "barrier_south"));
  s.walls.push_back(wall(1, 2.5 + 2 * (kLanes - 1), 24, 2.5 + 2 * (kLanes - 1), 0.9, rgb(215, 35, 30),
                         WallPattern::kHazard, "barrier_north"));
  s.walls.push_back(wall(1, 0.5, 1, 2.5 + 2 * (kLanes - 1), 0.9, rgb(215, 35, 30), WallPattern::kHazard, "barrier_west"));
  s.walls.push_back(wall(24, 0.5, 24, 2.5 + 2 * (kLanes - 1), 0.9, rgb(215, 35, 30), WallPattern::kHazard, "barrier_east"));
  // Centre line: along each lane, turning at the open ends.
  for (int k = 0; k < kLanes; ++k) {
    const double y = 1.5 + 2 * k;
    const bool eastward = k % 2 == 0;
    s.centre_line.push_back({eastward ? 2.0 : 23.0, y});
    s.centre_line.push_back({eastward ? 23.0 : 2.0, y});
  }
  // Two 1 m doors in lane 1 (walls narrowing the lane, with door frames).
  for (double x : {8.0, 16.0}) {
    const double y0 = 2.5, y1 = 4.5;
    s.walls.push_back(wall(x, y0, x, 3.0, 2.1, rgb(170, 120, 75), WallPattern::kDoor, "door_post"));
    s.walls.push_back(wall(x, 4.0, x, y1, 2.1, rgb(170, 120, 75), WallPattern::kDoor, "door_post"));
  }
  // Kerb and ramp zones in lane 2, a slalom of cones in lane 3.
  s.zones.push_back({{{6, 4.6}, {8, 4.6}, {8, 6.4}, {6, 6.4}}, ZoneKind::kKerb});
  s.zones.push_back({{{13, 4.6}, {16, 4.6}, {16, 6.4}, {13, 6.4}}, ZoneKind::kRamp});
  for (int i = 0; i < 6; ++i) s.cones.push_back({{5.0 + 2.5 * i, (i % 2 == 0) ? 7.1 : 7.9}, 0.15, 0.5});
  return s;
}

EyePose track_start() { return {2.5, 1.5, 0.0, 1.2}; }

bool builtin_world(const std::string& name, Scene* scene, EyePose* start) {
  if (name == "hall") {
    *scene = hall_scene();
    *start = hall_start();
  } else if (name == "track") {
    *scene = track_scene();
    *start = track_start();
  } else if (name == "corridor") {
    *scene = corridor_scene();
    *start = corridor_camera();
  } else {
    return false;
  }
  return true;
}

}  // namespace dome::render
