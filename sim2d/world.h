#pragma once
// A planar world: walls (polylines), obstacles (circles and convex polygons),
// zones (marked areas such as the kerb and the ramp), named start poses and
// the track's centre line. Built in: "hall" (empty 10 x 10 m, thesis 2.4.4)
// and "track" (the 2 m training course in a 25 x 25 m hall). The SPEC §5
// corridor is calib's (calib/corridor.h); apps/render/worlds.h makes it a
// World and knows all three names.
//
// JSON format (docs/SIM.md has the full description; lengths in metres,
// headings in degrees):
//   { "name": "hall",
//     "bounds": [xmin, ymin, xmax, ymax],           // the chair must start inside
//     "walls": [ {"name": "north", "points": [[x,y], ...], "closed": false} ],
//     "obstacles": [ {"name": "cone 1", "circle": [x, y, r]},
//                    {"name": "box", "polygon": [[x,y], ...]} ],   // convex, <= 8 corners
//     "zones": [ {"name": "kerb", "polygon": [[x,y], ...]} ],
//     "starts": [ {"name": "default", "pose": [x, y, heading_deg]} ],
//     "default_start": "default",
//     "centre_line": [[x,y], ...] }                  // optional
// "name", "bounds", "walls", "starts" are required; the others optional.
//
// To add a built-in world: write a function returning a World in world.cpp,
// add it to builtin_world(), and list it in builtin_world_names().

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim2d/pose.h"

namespace dome {
class JsonValue;
}

namespace dome::sim {

struct Wall {
  std::string name;
  std::vector<Vec2> points;  // polyline; closed joins the last point to the first
  bool closed = false;
};

struct Obstacle {
  std::string name;
  bool is_circle = true;
  Vec2 centre;                // circle
  double radius = 0;          // circle
  std::vector<Vec2> polygon;  // convex polygon, counter-clockwise or clockwise
};

struct Zone {
  std::string name;
  std::vector<Vec2> polygon;
};

struct NamedStart {
  std::string name;
  Pose2 pose;
};

struct World {
  // A world is a building or a track: within +-kMaxCoordinateM of the origin
  // (Box2D's single floats hold millimetres there) and with at most
  // kMaxPoints wall and obstacle points (the wall checks are quadratic).
  static constexpr double kMaxCoordinateM = 2000;
  static constexpr size_t kMaxPoints = 20000;

  std::string name;
  Vec2 min, max;  // bounds
  std::vector<Wall> walls;
  std::vector<Obstacle> obstacles;
  std::vector<Zone> zones;
  std::vector<NamedStart> starts;
  std::string default_start;
  std::vector<Vec2> centre_line;

  // The named start ("" = the default); throws InputError for an unknown name.
  const Pose2& start(const std::string& name = "") const;
  bool inside_bounds(Vec2 p) const;
  // Name of the first zone containing p, or "".
  std::string zone_at(Vec2 p) const;
  // Length of the centre line (0 without one).
  double centre_line_length() const;
  // The checks of the reader for a world built in code: throws InputError
  // naming the field as in JSON ("walls[2].points": the wall crosses itself,
  // a start outside the bounds or inside an obstacle, ...).
  void validate() const;
};

World hall_world();
World track_world();
std::vector<std::string> builtin_world_names();
// Throws InputError for an unknown name.
World builtin_world(const std::string& name);

// Parses and checks a world (missing fields, self-intersecting walls, starts
// outside the bounds or inside an obstacle) and throws InputError naming file,
// line and field.
World world_from_json(const JsonValue& j);
World read_world_file(const std::string& path);
// A built-in name, or a path to a JSON file (a name without '.' or '/' that
// is not built in is an unknown world).
World load_world(const std::string& name_or_path);
nlohmann::json to_json(const World& w);

// Point-in-polygon (even-odd rule).
bool point_in_polygon(const std::vector<Vec2>& polygon, Vec2 p);

}  // namespace dome::sim
