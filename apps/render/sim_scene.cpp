#include "apps/render/sim_scene.h"

#include <algorithm>
#include <cmath>

#include "apps/render/scene_worlds.h"

namespace dome::render {
namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }
Eigen::Vector2d v(dome::sim::Vec2 p) { return {p.x, p.y}; }

void add_outline(Scene* s, const std::vector<Eigen::Vector2d>& pts, bool closed, double h, Bgr c, WallPattern p,
                 const std::string& name) {
  for (size_t i = 0; i + 1 < pts.size() + (closed ? 1 : 0); ++i) {
    Wall w;
    w.a = pts[i];
    w.b = pts[(i + 1) % pts.size()];
    w.height_m = h;
    w.colour = c;
    w.pattern = p;
    w.name = name;
    s->walls.push_back(w);
  }
}

}  // namespace

Scene scene_from_world(const dome::sim::World& world, const SceneStyle& st) {
  if (world.name == "corridor") return corridor_scene();  // the §5 corridor with its marks
  Scene s;
  s.name = world.name;
  s.min = {world.min.x - 0.5, world.min.y - 0.5};
  s.max = {world.max.x + 0.5, world.max.y + 0.5};
  // A large world gets a coarser floor raster rather than one too big for
  // the renderer (CpuRenderer's limit of 64 Mtexels, with some margin).
  const double area = (s.max.x() - s.min.x()) * (s.max.y() - s.min.y());
  s.texel_m = std::max(s.texel_m, std::sqrt(area / 60e6));
  s.ceiling_m = world.name == "hall" ? st.hall_ceiling_m : st.track_ceiling_m;
  const double wall_m = s.ceiling_m;
  for (const auto& w : world.walls) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : w.points) pts.push_back(v(p));
    if (contains(w.name, "barrier")) {
      add_outline(&s, pts, w.closed, st.barrier_m, rgb(215, 35, 30), WallPattern::kHazard, w.name);
    } else if (contains(w.name, "door")) {
      add_outline(&s, pts, w.closed, st.door_m, rgb(170, 120, 75), WallPattern::kDoor, w.name);
    } else {
      add_outline(&s, pts, w.closed, wall_m, rgb(205, 200, 190), WallPattern::kPanels, w.name);
    }
  }
  for (const auto& o : world.obstacles) {
    if (o.is_circle && contains(o.name, "cone")) {
      s.cones.push_back({v(o.centre), o.radius, st.cone_m});
      continue;
    }
    std::vector<Eigen::Vector2d> pts;
    if (o.is_circle) {
      for (int k = 0; k < 16; ++k)
        pts.push_back(v(o.centre) + o.radius * Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8)));
    } else {
      for (const auto& p : o.polygon) pts.push_back(v(p));
    }
    add_outline(&s, pts, true, st.box_m, rgb(120, 150, 190), WallPattern::kPanels, o.name);
  }
  for (const auto& z : world.zones) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : z.polygon) pts.push_back(v(p));
    if (contains(z.name, "kerb")) s.zones.push_back({pts, ZoneKind::kKerb});
    if (contains(z.name, "ramp")) s.zones.push_back({pts, ZoneKind::kRamp});
  }
  for (const auto& p : world.centre_line) s.centre_line.push_back(v(p));
  return s;
}

}  // namespace dome::render
