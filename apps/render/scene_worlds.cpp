#include "apps/render/scene_worlds.h"

#include <algorithm>
#include <cmath>

#include "projection/core/error.h"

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
        case MarkLine::kFloorCentre:
          flat(&s.floor_marks, a0, a1, y - half, y + half);
          break;
        case MarkLine::kCeilingCentre:
          flat(&s.ceiling_marks, a0, a1, y - half, y + half);
          break;
        case MarkLine::kWallLeft:
          left.decals.push_back({mid, m.centre_m.y(), len, o.mark_size_m});
          break;
        case MarkLine::kWallRight:
          right.decals.push_back({mid, m.centre_m.y(), len, o.mark_size_m});
          break;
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

}  // namespace dome::render

namespace dome::render {

sim::World corridor_world(const dome::CorridorScene& c) {
  // The frame of corridor_scene: x along the corridor from the near end, y
  // across it from the right wall.
  const dome::CorridorOptions& o = c.options;
  const double len = o.length_m, wid = o.width_m;
  sim::World w;
  w.name = "corridor";
  w.min = {0, 0};
  w.max = {len, wid};
  auto wall = [](std::string name, sim::Vec2 a, sim::Vec2 b) {
    return sim::Wall{std::move(name), {a, b}, false};
  };
  w.walls = {wall("right wall", {0, 0}, {len, 0}), wall("far end", {len, 0}, {len, wid}),
             wall("left wall", {len, wid}, {0, wid}), wall("near end", {0, wid}, {0, 0})};
  w.starts = {{"default", {o.camera_from_near_end_m, wid / 2, 0}}};
  w.default_start = "default";
  w.centre_line = {{0.5, wid / 2}, {len - 0.5, wid / 2}};
  w.validate();
  return w;
}

sim::World corridor_world() { return corridor_world(dome::make_corridor_scene()); }

std::vector<std::string> world_names() {
  std::vector<std::string> names = sim::builtin_world_names();
  names.push_back("corridor");
  return names;
}

sim::World load_world(const std::string& name_or_path) {
  if (name_or_path == "corridor") return corridor_world();
  const std::vector<std::string> names = world_names();
  const bool a_name =
      name_or_path.find('.') == std::string::npos && name_or_path.find('/') == std::string::npos;
  if (a_name && std::find(names.begin(), names.end(), name_or_path) == names.end()) {
    throw InputError("", 0, "world",
                     "unknown world '" + name_or_path + "' (hall, track, corridor, or a .json file)");
  }
  return sim::load_world(name_or_path);
}

}  // namespace dome::render
