#pragma once
// The 2.5-D world as the renderer sees it: plain data, no behaviour. World
// coordinates are the simulation's plane: x, y in metres, heading in radians
// counter-clockwise from +x; heights in metres above the floor. Everything
// stands on the floor (walls, barriers, doors, cones), which is what lets the
// renderer cast one ray per face column (cpu_renderer.h).
//
// To add a kind of object: add a plain struct here and a vector of it to
// Scene, then teach CpuRenderer to collect its hits (walls and cones show the
// two patterns: a vertical segment, and a billboard facing the eye).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace dome::render {

struct Bgr {
  std::uint8_t b = 0, g = 0, r = 0;
  bool operator==(const Bgr& o) const { return b == o.b && g == o.g && r == o.r; }
};
constexpr Bgr rgb(int r, int g, int b) {
  return Bgr{static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(r)};
}

// How a vertical surface is painted.
enum class WallPattern : std::uint8_t {
  kPlain,    // one colour (the corridor's black walls)
  kPanels,   // panels every 0.5 m and a skirting board: motion cues
  kHazard,   // red and white bands (barriers)
  kDoor,     // door leaf with a frame
};

// A rectangle painted on a wall: `along_m` from the segment's start a, at
// height `z_m`, both at its centre.
struct WallDecal {
  double along_m = 0.0, z_m = 0.0, width_m = 0.1, height_m = 0.1;
  Bgr colour = rgb(255, 255, 255);
};

// A wall, barrier or door: the vertical rectangle over segment a-b, from the
// floor to `height_m`. Seen from both sides.
struct Wall {
  Eigen::Vector2d a{0, 0}, b{1, 0};
  double height_m = 2.5;
  Bgr colour = rgb(200, 196, 188);
  WallPattern pattern = WallPattern::kPanels;
  std::string name;  // object name, as collisions report it
  std::vector<WallDecal> decals;
};

// A traffic cone, drawn as a billboard facing the eye with a triangular
// outline (exact for a cone seen from its base height, close enough above).
struct Cone {
  Eigen::Vector2d centre{0, 0};
  double radius_m = 0.15;
  double height_m = 0.5;
};

// A filled polygon on the floor or the ceiling (markings, zones, marks).
struct FlatShape {
  std::vector<Eigen::Vector2d> polygon;  // world coordinates, any orientation
  Bgr colour = rgb(255, 255, 255);
};

enum class ZoneKind : std::uint8_t { kKerb, kRamp };
// A kerb or ramp zone on the floor (drawn flat: the world is 2.5-D).
struct Zone {
  std::vector<Eigen::Vector2d> polygon;
  ZoneKind kind = ZoneKind::kKerb;
};

struct Scene {
  std::string name;
  // Floor and ceiling rasters cover [min, max]; outside, the floor shows
  // `floor_outside` and the ceiling `ceiling_colour`.
  Eigen::Vector2d min{-10, -10}, max{10, 10};
  double texel_m = 0.02;  // raster resolution of floor and ceiling

  bool floor_tiles = true;  // 0.5 m tiles with per-tile shade: motion cues
  Bgr floor_colour = rgb(150, 140, 125);
  Bgr floor_outside = rgb(90, 90, 90);
  double ceiling_m = 3.0;  // <= 0: no ceiling, sky above
  bool ceiling_panels = true;
  Bgr ceiling_colour = rgb(225, 225, 220);
  Bgr sky_colour = rgb(150, 190, 235);

  std::vector<Wall> walls;
  std::vector<Cone> cones;
  std::vector<Zone> zones;
  std::vector<FlatShape> floor_marks;    // track markings, centre line, corridor marks
  std::vector<FlatShape> ceiling_marks;  // corridor marks on the ceiling
  std::vector<Eigen::Vector2d> centre_line;  // drawn as a floor marking when non-empty
  double centre_line_width_m = 0.05;
  Bgr centre_line_colour = rgb(240, 210, 40);
};

// A quad of the given centre, direction (unit) and size, for FlatShape.
std::vector<Eigen::Vector2d> oriented_rect(const Eigen::Vector2d& centre, const Eigen::Vector2d& along,
                                           double length_m, double width_m);

}  // namespace dome::render
