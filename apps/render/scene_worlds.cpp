#include "apps/render/scene_worlds.h"

#include <cmath>

namespace dome::render {
using dome::CorridorMark;
using dome::MarkLine;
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

}  // namespace

Scene corridor_scene(const dome::CorridorScene& c) {
  const dome::CorridorOptions& o = c.options;
  Scene s;
  s.name = "corridor";
  const double w = o.width_m, h = o.height_m, half = o.mark_size_m / 2, yc = o.width_m / 2;
  auto world_x = [](const Eigen::Vector3d& p) { return -p.z(); };
  auto world_y = [yc](const Eigen::Vector3d& p) { return yc - p.x(); };
  s.min = {-0.01, -0.01};
  s.max = {o.length_m + 0.01, w + 0.01};
  s.texel_m = 0.005;  // marks 20 texels across: centroids far below a pixel
  s.floor_tiles = false;
  s.floor_colour = s.floor_outside = rgb(0, 0, 0);
  s.ceiling_m = h;
  s.ceiling_panels = false;
  s.ceiling_colour = rgb(0, 0, 0);
  const Bgr black = rgb(0, 0, 0);
  // Names as in sim2d's corridor world. Left (+y) is the corridor's -x side.
  Wall left = wall(0, w, o.length_m, w, h, black, WallPattern::kPlain, "left wall");
  Wall right = wall(0, 0, o.length_m, 0, h, black, WallPattern::kPlain, "right wall");
  // A mark is [along - half, along + half]; a broken one loses the bar's
  // width across its middle (the bar runs across the corridor).
  auto pieces = [&](const CorridorMark& m, double along) {
    std::vector<std::pair<double, double>> out;
    const double bar = m.broken ? o.broken_bar_m / 2 : 0.0;
    if (bar > 0) {
      out = {{along - half, along - bar}, {along + bar, along + half}};
    } else {
      out = {{along - half, along + half}};
    }
    return out;
  };
  auto flat = [&](std::vector<FlatShape>* into, double x0, double x1, double y0, double y1) {
    FlatShape f;
    f.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    into->push_back(f);
  };
  for (const CorridorMark& m : c.marks) {
    const double x = world_x(m.centre_m), y = world_y(m.centre_m);
    for (const auto& [a0, a1] : pieces(m, x)) {
      const double len = a1 - a0, mid = (a0 + a1) / 2;
      switch (m.line) {
        case MarkLine::kFloorCentre: flat(&s.floor_marks, a0, a1, y - half, y + half); break;
        case MarkLine::kCeilingCentre: flat(&s.ceiling_marks, a0, a1, y - half, y + half); break;
        case MarkLine::kWallLeft: left.decals.push_back({mid, m.centre_m.y(), len, o.mark_size_m}); break;
        case MarkLine::kWallRight: right.decals.push_back({mid, m.centre_m.y(), len, o.mark_size_m}); break;
        // Folded over the edge: half on the floor or ceiling, half on the wall.
        case MarkLine::kFloorLeft:
          flat(&s.floor_marks, a0, a1, w - half, w);
          left.decals.push_back({mid, half / 2, len, half});
          break;
        case MarkLine::kFloorRight:
          flat(&s.floor_marks, a0, a1, 0, half);
          right.decals.push_back({mid, half / 2, len, half});
          break;
        case MarkLine::kCeilingLeft:
          flat(&s.ceiling_marks, a0, a1, w - half, w);
          left.decals.push_back({mid, h - half / 2, len, half});
          break;
        case MarkLine::kCeilingRight:
          flat(&s.ceiling_marks, a0, a1, 0, half);
          right.decals.push_back({mid, h - half / 2, len, half});
          break;
      }
    }
  }
  s.walls.push_back(left);
  s.walls.push_back(right);
  s.walls.push_back(wall(0, 0, 0, w, h, black, WallPattern::kPlain, "near end"));
  s.walls.push_back(wall(o.length_m, 0, o.length_m, w, h, black, WallPattern::kPlain, "far end"));
  return s;
}

Scene corridor_scene() { return corridor_scene(dome::make_corridor_scene()); }

EyePose corridor_camera(const dome::CorridorScene& c) {
  return {-c.camera_m.z(), c.options.width_m / 2 - c.camera_m.x(), 0.0, c.camera_m.y()};
}
EyePose corridor_camera() { return corridor_camera(dome::make_corridor_scene()); }

std::vector<BodyBox> corridor_chair(const dome::CorridorScene& c) {
  std::vector<BodyBox> out;
  for (const dome::CorridorBox& b : c.wheelchair) {
    // Corridor x right = chair lateral; ahead of the eye = camera z - z.
    out.push_back({b.min_m.x(), b.max_m.x(), b.min_m.y(), b.max_m.y(), c.camera_m.z() - b.max_m.z(),
                   c.camera_m.z() - b.min_m.z()});
  }
  return out;
}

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
