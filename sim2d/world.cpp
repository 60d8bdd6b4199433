#include "sim2d/world.h"

#include <cmath>

#include "projection/core/error.h"
#include "projection/core/json.h"
#include "projection/core/text.h"
#include "projection/core/units.h"

namespace dome::sim {
namespace {

Wall wall(std::string name, std::vector<Vec2> points, bool closed = false) {
  return Wall{std::move(name), std::move(points), closed};
}

Obstacle circle(std::string name, double x, double y, double r) {
  Obstacle o;
  o.name = std::move(name);
  o.centre = {x, y};
  o.radius = r;
  return o;
}

Obstacle box(std::string name, double x0, double y0, double x1, double y1) {
  Obstacle o;
  o.name = std::move(name);
  o.is_circle = false;
  o.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return o;
}

Zone rect_zone(std::string name, double x0, double y0, double x1, double y1) {
  return Zone{std::move(name), {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

// Proper or touching intersection of segments ab and cd.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](Vec2 p, Vec2 q, Vec2 r, double cr) {  // r on segment pq, given collinear
    return cr == 0 && std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

// Index of the first segment that crosses a non-adjacent one, or -1.
int self_intersection(const Wall& w) {
  const size_t n = w.points.size();
  const size_t segs = w.closed ? n : n - 1;
  for (size_t i = 0; i < segs; ++i) {
    for (size_t j = i + 2; j < segs; ++j) {
      if (w.closed && i == 0 && j == segs - 1) continue;  // adjacent through the closing point
      if (segments_intersect(w.points[i], w.points[(i + 1) % n], w.points[j], w.points[(j + 1) % n]))
        return static_cast<int>(j);
    }
  }
  return -1;
}

bool inside_obstacle(const Obstacle& o, Vec2 p) {
  if (o.is_circle) return norm(p - o.centre) < o.radius;
  return point_in_polygon(o.polygon, p);
}

bool convex(const std::vector<Vec2>& poly) {
  const size_t n = poly.size();
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const double c = cross(poly[(i + 1) % n] - poly[i], poly[(i + 2) % n] - poly[(i + 1) % n]);
    if (c == 0) continue;
    const int s = c > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError("", 0, path, message);
}

}  // namespace

void World::validate() const {
  const World& w = *this;
  if (!(w.max.x > w.min.x && w.max.y > w.min.y)) fail("bounds", "need xmin < xmax and ymin < ymax");
  for (const double c : {w.min.x, w.min.y, w.max.x, w.max.y}) {
    if (!(std::abs(c) <= kMaxCoordinateM)) {
      fail("bounds", "coordinates must lie within +-" + number_text(kMaxCoordinateM) +
                         " m (Box2D loses precision far from the origin), got " + number_text(c));
    }
  }
  size_t points = 0;
  for (const Wall& wall : w.walls) points += wall.points.size();
  for (const Obstacle& o : w.obstacles) points += o.polygon.size() + 1;
  if (points > kMaxPoints)
    fail("walls", "the walls and obstacles have " + std::to_string(points) + " points, more than the limit of " +
                      std::to_string(kMaxPoints));
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const Wall& wall = w.walls[i];
    const std::string path = json_path(json_path("walls", i), "points");
    if (wall.points.size() < 2) fail(path, "a wall needs at least 2 points");
    for (size_t k = 0; k + 1 < wall.points.size(); ++k)
      if (norm(wall.points[k + 1] - wall.points[k]) < 1e-4)
        fail(json_path(path, k + 1), "repeats the previous point");
    const int at = self_intersection(wall);
    if (at >= 0) fail(path, "the wall '" + wall.name + "' crosses itself at segment " + std::to_string(at));
  }
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    const Obstacle& o = w.obstacles[i];
    const std::string path = json_path("obstacles", i);
    if (o.is_circle && !(o.radius > 0)) fail(json_path(path, "circle"), "the radius must be positive");
    if (!o.is_circle && (o.polygon.size() < 3 || o.polygon.size() > 8 || !convex(o.polygon)))
      fail(json_path(path, "polygon"), "need a convex polygon of 3 to 8 corners");
  }
  for (size_t i = 0; i < w.zones.size(); ++i)
    if (w.zones[i].polygon.size() < 3)
      fail(json_path(json_path("zones", i), "polygon"), "need 3 or more corners");
  if (w.starts.empty()) fail("starts", "need at least one start");
  for (size_t i = 0; i < w.starts.size(); ++i) {
    const Pose2& s = w.starts[i].pose;
    const std::string path = json_path(json_path("starts", i), "pose");
    if (!w.inside_bounds({s.x, s.y}))
      fail(path, "the start '" + w.starts[i].name + "' is outside the world's bounds");
    for (const Obstacle& o : w.obstacles)
      if (inside_obstacle(o, {s.x, s.y}))
        fail(path, "the start '" + w.starts[i].name + "' is inside the obstacle '" + o.name + "'");
  }
  bool found = w.default_start.empty();
  for (const auto& s : w.starts) found = found || s.name == w.default_start;
  if (!found) fail("default_start", "no start named '" + w.default_start + "'");
  // Path (control/path.h) drops consecutive points closer than 1e-9 m: a line
  // must keep two after that, or there is no direction to follow.
  if (!w.centre_line.empty() && !(w.centre_line_length() > 1e-9))
    fail("centre_line", "need at least 2 distinct points");
}

namespace {

std::vector<Vec2> read_points(const JsonValue& value) {
  std::vector<Vec2> pts;
  for (const JsonValue& p : value.elements()) {
    const Eigen::Vector2d xy = p.vector2();
    pts.push_back({xy.x(), xy.y()});
  }
  return pts;
}

std::vector<JsonValue> read_list(const JsonValue& j, const char* key, bool required) {
  if (!required && !j.has(key)) return {};
  return j[key].elements();
}

}  // namespace

const Pose2& World::start(const std::string& start_name) const {
  const std::string& want = start_name.empty() ? default_start : start_name;
  if (want.empty() && !starts.empty()) return starts.front().pose;
  for (const auto& s : starts)
    if (s.name == want) return s.pose;
  std::string names;
  for (const auto& s : starts) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError("", 0, "start",
                   "the world '" + name + "' has no start '" + want + "' (it has: " + names + ")");
}

bool World::inside_bounds(Vec2 p) const { return p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y; }

std::string World::zone_at(Vec2 p) const {
  for (const auto& z : zones)
    if (point_in_polygon(z.polygon, p)) return z.name;
  return "";
}

double World::centre_line_length() const {
  double len = 0;
  for (size_t i = 1; i < centre_line.size(); ++i) len += norm(centre_line[i] - centre_line[i - 1]);
  return len;
}

bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  }
  return in;
}

World hall_world() {
  // Thesis 2.4.4: the empty 10 x 10 m hall.
  World w;
  w.name = "hall";
  w.min = {0, 0};
  w.max = {10, 10};
  w.walls = {wall("south wall", {{0, 0}, {10, 0}}), wall("east wall", {{10, 0}, {10, 10}}),
             wall("north wall", {{10, 10}, {0, 10}}), wall("west wall", {{0, 10}, {0, 0}})};
  // SPEC §11: 1.5 m from the middle of one wall, facing the opposite wall.
  w.starts = {{"default", {5, 1.5, 90 * kDeg}}, {"centre", {5, 5, 90 * kDeg}}};
  w.default_start = "default";
  return w;
}

World track_world() {
  // Thesis 2.4.4 (Fig. 2.8): a 2 m wide course inside a 25 x 25 m hall, with
  // two 1 m doors, narrow passages, traffic cones, an obstacle course, a kerb
  // and a ramp. Here it is a serpentine of 12 lanes, 2 m wide, joined by
  // U-turns of 1 m centre-line radius and a slalom of cones; 25 x 25 m holds
  // about 300 m of 2 m wide course, so the centre line is shorter than the
  // thesis's "approximately 360 m" (whose hall must have been larger).
  World w;
  w.name = "track";
  const double size = 25, lane = 2;
  const int lanes = 12;
  w.min = {0, 0};
  w.max = {size, size};
  w.walls = {wall("hall south wall", {{0, 0}, {size, 0}}), wall("hall east wall", {{size, 0}, {size, size}}),
             wall("hall north wall", {{size, size}, {0, size}}), wall("hall west wall", {{0, size}, {0, 0}})};
  // Dividers between lane i and i+1: open at the east end for even i, at the
  // west end for odd i; the lanes above the last are closed off.
  for (int i = 0; i < lanes - 1; ++i) {
    const double y = lane * (i + 1);
    const bool open_east = i % 2 == 0;
    w.walls.push_back(
        wall("barrier " + std::to_string(i + 1), open_east ? std::vector<Vec2>{{0, y}, {size - lane, y}}
                                                           : std::vector<Vec2>{{lane, y}, {size, y}}));
  }
  w.walls.push_back(wall("top barrier", {{0, lane * lanes}, {size, lane * lanes}}));
  // Centre line: east along lane 0, U-turn, west along lane 1, ...
  const double r = lane / 2;
  for (int i = 0; i < lanes; ++i) {
    const double y = lane * i + r;
    const bool east = i % 2 == 0;
    const double x_from = i == 0 ? 0.5 : (east ? lane : size - lane);
    const double x_to = i == lanes - 1 ? (east ? size - 0.5 : 0.5) : (east ? size - lane : lane);
    const int n = 40;
    for (int k = 0; k <= n; ++k) {
      const double x = x_from + (x_to - x_from) * k / n;
      if (!w.centre_line.empty() && norm(w.centre_line.back() - Vec2{x, y}) < 1e-9) continue;
      w.centre_line.push_back({x, y});
    }
    if (i == lanes - 1) break;
    // Semicircle about the divider's end.
    const Vec2 c{east ? size - lane : lane, lane * (i + 1)};
    for (int k = 1; k < 16; ++k) {
      const double a = -M_PI / 2 + M_PI * k / 16;
      w.centre_line.push_back({c.x + (east ? 1 : -1) * r * std::cos(a), c.y + r * std::sin(a)});
    }
  }
  auto lane_y = [&](int i) { return lane * i + r; };
  // Traffic cones: a slalom in lane 1 and single cones in lane 8.
  for (int k = 0; k < 6; ++k)
    w.obstacles.push_back(
        circle("cone " + std::to_string(k + 1), 6 + 2.5 * k, lane_y(1) + (k % 2 ? 0.5 : -0.5), 0.15));
  for (int k = 0; k < 3; ++k)
    w.obstacles.push_back(
        circle("cone " + std::to_string(k + 7), 7 + 5 * k, lane_y(8) + (k % 2 ? -0.45 : 0.45), 0.15));
  // Two 1 m doors (lanes 3 and 7): a wall across the lane with a 1 m gap.
  for (int d = 0; d < 2; ++d) {
    const int li = d == 0 ? 3 : 7;
    const double x = 12.5, y0 = lane * li, yc = lane_y(li);
    w.walls.push_back(wall("door " + std::to_string(d + 1) + " frame a", {{x, y0}, {x, yc - 0.5}}));
    w.walls.push_back(wall("door " + std::to_string(d + 1) + " frame b", {{x, yc + 0.5}, {x, y0 + lane}}));
  }
  // Narrow passage (lane 5): barriers narrowing the lane to 1.2 m for 4 m.
  w.obstacles.push_back(box("narrow passage left", 9, lane * 5, 13, lane_y(5) - 0.6));
  w.obstacles.push_back(box("narrow passage right", 9, lane_y(5) + 0.6, 13, lane * 6));
  // Obstacle course (lane 10): boxes to weave between.
  for (int k = 0; k < 4; ++k) {
    const double x = 6 + 3.5 * k, y = lane_y(10) + (k % 2 ? 0.4 : -0.4);
    w.obstacles.push_back(box("obstacle " + std::to_string(k + 1), x - 0.3, y - 0.3, x + 0.3, y + 0.3));
  }
  // Kerb (7 cm, lane 4) and the 10 degree ramp (lane 6), marked as zones.
  w.zones = {rect_zone("kerb", 16, lane * 4, 16.5, lane * 5),
             rect_zone("ramp", 5, lane * 6, 8, lane * 7),
             rect_zone("obstacle course", 4, lane * 10, 18, lane * 11),
             rect_zone("narrow passage", 9, lane * 5, 13, lane * 6),
             rect_zone("door 1", 12, lane * 3, 13, lane * 4),
             rect_zone("door 2", 12, lane * 7, 13, lane * 8)};
  w.starts.push_back({"default", {1.0, lane_y(0), 0}});
  for (int i = 0; i < lanes; ++i) {
    const bool east = i % 2 == 0;
    w.starts.push_back({"lane " + std::to_string(i), {east ? 3.0 : size - 3.0, lane_y(i), east ? 0 : M_PI}});
  }
  w.default_start = "default";
  return w;
}

std::vector<std::string> builtin_world_names() { return {"hall", "track"}; }

World builtin_world(const std::string& name) {
  if (name == "hall") return hall_world();
  if (name == "track") return track_world();
  throw InputError("", 0, "world", "unknown world '" + name + "' (hall, track, or a .json file)");
}

World world_from_json(const JsonValue& j) {
  j.allow_only(
      {"name", "bounds", "walls", "obstacles", "zones", "starts", "default_start", "centre_line", "comment"});
  World w;
  w.name = j["name"].string();
  const auto b = j["bounds"].elements(4, "numbers [xmin, ymin, xmax, ymax]");
  w.min = {b[0].number(), b[1].number()};
  w.max = {b[2].number(), b[3].number()};
  for (const JsonValue& o : read_list(j, "walls", true)) {
    Wall wl;
    wl.name = o["name"].string();
    wl.points = read_points(o["points"]);
    if (o.has("closed")) wl.closed = o["closed"].boolean();
    w.walls.push_back(std::move(wl));
  }
  for (const JsonValue& v : read_list(j, "obstacles", false)) {
    Obstacle o;
    o.name = v["name"].string();
    if (v.has("circle")) {
      const auto c = v["circle"].elements(3, "numbers [x, y, radius]");
      o.centre = {c[0].number(), c[1].number()};
      o.radius = c[2].number();
    } else if (v.has("polygon")) {
      o.is_circle = false;
      o.polygon = read_points(v["polygon"]);
    } else {
      j.document().fail(json_path(v.path(), "circle"),
                        "missing field (an obstacle needs \"circle\" or \"polygon\")");
    }
    w.obstacles.push_back(std::move(o));
  }
  for (const JsonValue& z : read_list(j, "zones", false))
    w.zones.push_back({z["name"].string(), read_points(z["polygon"])});
  for (const JsonValue& v : read_list(j, "starts", true)) {
    NamedStart s;
    s.name = v["name"].string();
    const auto p = v["pose"].elements(3, "numbers [x, y, heading_deg]");
    s.pose = {p[0].number(), p[1].number(), wrap_angle(p[2].number() * kDeg)};
    w.starts.push_back(s);
  }
  w.default_start =
      j.has("default_start") ? j["default_start"].string() : (w.starts.empty() ? "" : w.starts.front().name);
  if (j.has("centre_line")) w.centre_line = read_points(j["centre_line"]);
  j.check([&] { w.validate(); });
  return w;
}

World read_world_file(const std::string& path) { return world_from_json(JsonDocument::read(path).root()); }

World load_world(const std::string& name_or_path) {
  for (const auto& n : builtin_world_names())
    if (n == name_or_path) return builtin_world(n);
  if (name_or_path.find('.') == std::string::npos && name_or_path.find('/') == std::string::npos)
    return builtin_world(name_or_path);  // throws: unknown name
  return read_world_file(name_or_path);
}

nlohmann::json to_json(const World& w) {
  auto pts = [](const std::vector<Vec2>& p) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : p) a.push_back({v.x, v.y});
    return a;
  };
  nlohmann::json j;
  j["name"] = w.name;
  j["bounds"] = {w.min.x, w.min.y, w.max.x, w.max.y};
  j["walls"] = nlohmann::json::array();
  for (const auto& wl : w.walls) {
    nlohmann::json o = {{"name", wl.name}, {"points", pts(wl.points)}};
    if (wl.closed) o["closed"] = true;
    j["walls"].push_back(o);
  }
  j["obstacles"] = nlohmann::json::array();
  for (const auto& o : w.obstacles) {
    if (o.is_circle)
      j["obstacles"].push_back({{"name", o.name}, {"circle", {o.centre.x, o.centre.y, o.radius}}});
    else
      j["obstacles"].push_back({{"name", o.name}, {"polygon", pts(o.polygon)}});
  }
  j["zones"] = nlohmann::json::array();
  for (const auto& z : w.zones) j["zones"].push_back({{"name", z.name}, {"polygon", pts(z.polygon)}});
  j["starts"] = nlohmann::json::array();
  for (const auto& s : w.starts)
    j["starts"].push_back({{"name", s.name}, {"pose", {s.pose.x, s.pose.y, s.pose.heading / kDeg}}});
  j["default_start"] = w.default_start;
  if (!w.centre_line.empty()) j["centre_line"] = pts(w.centre_line);
  return j;
}

}  // namespace dome::sim
