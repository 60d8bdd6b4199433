#include "sim2d/control/path.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "projection/core/checks.h"
#include "projection/core/error.h"

namespace dome::sim::control {
namespace {

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  const double u = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + u * ab));
}

// The walls and obstacles as plain shapes, optionally only those near a point.
struct Scene {
  std::vector<std::pair<Vec2, Vec2>> segments;
  std::vector<const Obstacle*> obstacles;
};

double obstacle_reach(const Obstacle& o, Vec2 p) {
  if (o.is_circle) return norm(p - o.centre) - o.radius;
  double d = std::numeric_limits<double>::infinity();
  for (const Vec2& q : o.polygon) d = std::min(d, norm(p - q));
  double r = 0;  // distance to the nearest corner minus the polygon's size bounds the true distance
  for (const Vec2& q : o.polygon) r = std::max(r, norm(q - o.polygon[0]));
  return d - 2 * r;  // a lower bound: no point of the polygon is further than 2r from a corner
}

Scene scene_near(const World& w, Vec2 p, double radius) {
  Scene s;
  for (const Wall& wall : w.walls) {
    const size_t n = wall.points.size();
    for (size_t i = 0; i + 1 < n || (wall.closed && n > 2 && i < n); ++i) {
      const Vec2 a = wall.points[i], b = wall.points[(i + 1) % n];
      if (segment_distance(p, a, b) <= radius) s.segments.push_back({a, b});
    }
  }
  for (const Obstacle& o : w.obstacles) {
    if (obstacle_reach(o, p) <= radius) s.obstacles.push_back(&o);
  }
  return s;
}

// Distance from p to the scene (negative inside an obstacle).
double point_clearance(const Scene& scene, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : scene.segments) best = std::min(best, segment_distance(p, a, b));
  for (const Obstacle* o : scene.obstacles) {
    if (o->is_circle) {
      best = std::min(best, norm(p - o->centre) - o->radius);
      continue;
    }
    double d = std::numeric_limits<double>::infinity();
    const size_t n = o->polygon.size();
    for (size_t i = 0; i < n; ++i)
      d = std::min(d, segment_distance(p, o->polygon[i], o->polygon[(i + 1) % n]));
    best = std::min(best, point_in_polygon(o->polygon, p) ? -d : d);
  }
  return best;
}

double body_clearance_in(const Scene& scene, const Pose2& pose, const PathOptions& o) {
  const Vec2 f{std::cos(pose.heading), std::sin(pose.heading)};
  const Vec2 l{-f.y, f.x};
  const Vec2 c{pose.x, pose.y};
  double best = std::numeric_limits<double>::infinity();
  // Points along the body's outline, every ~0.3 m.
  const double xs[] = {-o.body_back_m, 0.0, 0.3, 0.6, o.body_front_m};
  for (double x : xs) {
    for (double side : {-1.0, 1.0})
      best = std::min(best, point_clearance(scene, c + x * f + (side * o.body_half_width_m) * l));
  }
  for (double y : {-0.16, 0.0, 0.16}) {
    best = std::min(best, point_clearance(scene, c + o.body_front_m * f + y * l));
    best = std::min(best, point_clearance(scene, c - o.body_back_m * f + y * l));
  }
  return best;
}

}  // namespace

Path::Path(std::vector<Vec2> points) {
  for (const Vec2& p : points) {
    if (!points_.empty() && norm(p - points_.back()) < 1e-9) continue;
    s_.push_back(points_.empty() ? 0 : s_.back() + norm(p - points_.back()));
    points_.push_back(p);
  }
}

size_t Path::segment(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const size_t i = it == s_.begin() ? 0 : static_cast<size_t>(it - s_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Vec2 Path::at(double s) const {
  if (points_.empty()) return {0, 0};
  if (points_.size() == 1) return points_[0];
  s = std::clamp(s, 0.0, length());
  const size_t i = segment(s);
  const double len = s_[i + 1] - s_[i];
  return points_[i] + ((s - s_[i]) / len) * (points_[i + 1] - points_[i]);
}

Vec2 Path::tangent(double s) const {
  if (empty()) return {1, 0};
  const size_t i = segment(std::clamp(s, 0.0, length()));
  const Vec2 d = points_[i + 1] - points_[i];
  return (1 / norm(d)) * d;
}

double Path::project(Vec2 p, double s_hint, double back, double ahead) const {
  if (empty()) return 0;
  size_t first = 0, last = points_.size() - 2;
  if (s_hint >= 0) {
    first = segment(std::max(0.0, s_hint - back));
    last = segment(std::min(length(), s_hint + ahead));
  }
  double best_d = std::numeric_limits<double>::infinity(), best_s = 0;
  for (size_t i = first; i <= last; ++i) {
    const Vec2 a = points_[i], ab = points_[i + 1] - a;
    const double len2 = dot(ab, ab);
    const double u = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
    const Vec2 e = p - (a + u * ab);
    const double d = dot(e, e);  // squared: the nearest is the same, without a hypot per segment
    if (d < best_d) {
      best_d = d;
      best_s = s_[i] + u * (s_[i + 1] - s_[i]);
    }
  }
  return best_s;
}

double Path::lateral(Vec2 p, double s) const { return cross(tangent(s), p - at(s)); }

double body_clearance(const World& world, const Pose2& pose, const PathOptions& o) {
  return body_clearance_in(scene_near(world, {pose.x, pose.y}, std::numeric_limits<double>::infinity()), pose,
                           o);
}

ClearanceMap::ClearanceMap(const World& world, double cell_m) : origin_(world.min), cell_(cell_m) {
  nx_ = static_cast<int>(std::ceil((world.max.x - world.min.x) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((world.max.y - world.min.y) / cell_)) + 1;
  values_.resize(static_cast<size_t>(nx_) * static_cast<size_t>(ny_));
  // Blocks of 1 m: gather what is near each block once, then fill its cells.
  const int block = std::max(1, static_cast<int>(std::lround(1.0 / cell_)));
  const double cap = 1.5;  // clearance beyond this is reported as this (nothing needs more)
  for (int by = 0; by < ny_; by += block) {
    for (int bx = 0; bx < nx_; bx += block) {
      const Vec2 centre = origin_ + Vec2{(bx + 0.5 * block) * cell_, (by + 0.5 * block) * cell_};
      const Scene scene = scene_near(world, centre, cap + block * cell_);
      for (int y = by; y < std::min(ny_, by + block); ++y) {
        for (int x = bx; x < std::min(nx_, bx + block); ++x) {
          const double d = point_clearance(scene, origin_ + Vec2{x * cell_, y * cell_});
          values_[static_cast<size_t>(y) * static_cast<size_t>(nx_) + static_cast<size_t>(x)] =
              static_cast<float>(std::min(d, cap));
        }
      }
    }
  }
}

double ClearanceMap::at(Vec2 p) const {
  // Nearest cell; truncating (v + 0.5) rounds as lround does for v >= -0.5,
  // and below that the point is outside anyway. The hot call of the rollouts.
  const double fx = (p.x - origin_.x) / cell_ + 0.5, fy = (p.y - origin_.y) / cell_ + 0.5;
  if (!(fx >= 0 && fy >= 0)) return 0;
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  if (x >= nx_ || y >= ny_) return 0;
  return values_[static_cast<size_t>(y) * static_cast<size_t>(nx_) + static_cast<size_t>(x)];
}

double ClearanceMap::body(const Pose2& pose, const PathOptions& o) const {
  const Vec2 f{std::cos(pose.heading), std::sin(pose.heading)};
  const Vec2 l{-f.y, f.x};
  const Vec2 c{pose.x, pose.y};
  double best = 1e9;
  // The outline every ~0.1 m: a door frame is a thin wall that coarser
  // sampling would let slip between two points.
  const double length = o.body_front_m + o.body_back_m;
  const int n = std::max(2, static_cast<int>(std::ceil(length / 0.1)));
  for (int i = 0; i <= n; ++i) {
    const double x = -o.body_back_m + length * i / n;
    best = std::min(best, at(c + x * f + o.body_half_width_m * l));
    best = std::min(best, at(c + x * f - o.body_half_width_m * l));
  }
  for (double y : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
    best = std::min(best, at(c + o.body_front_m * f + y * l));
    best = std::min(best, at(c - o.body_back_m * f + y * l));
  }
  return best;
}

void PathOptions::validate() const {
  require_positive(spacing_m, "spacing_m");
  require_positive(offset_step_m, "offset_step_m");
  require_positive(smoothing_m, "smoothing_m");
  require_positive(body_front_m, "body_front_m");
  require_positive(body_back_m, "body_back_m");
  require_positive(body_half_width_m, "body_half_width_m");
  require_non_negative(max_offset_m, "max_offset_m");
  require_non_negative(enough_clearance_m, "enough_clearance_m");
}

Path plan_path(const World& world, const PathOptions& o) {
  o.validate();
  const Path centre(world.centre_line);
  if (centre.empty()) {
    throw InputError(
        "", 0, "centre_line",
        "world '" + world.name + "' has no centre line to follow (need 2 distinct points or more)");
  }
  const size_t n = static_cast<size_t>(std::ceil(centre.length() / o.spacing_m)) + 1;
  std::vector<double> offset(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const double s = std::min(centre.length(), i * o.spacing_m);
    const Vec2 p = centre.at(s), t = centre.tangent(s);
    const Vec2 left{-t.y, t.x};
    const double heading = std::atan2(t.y, t.x);
    // Only what the body can reach from here matters (it is ~1.3 m long).
    const Scene scene =
        scene_near(world, p, o.max_offset_m + o.body_front_m + o.body_half_width_m + o.enough_clearance_m);
    double best_score = -std::numeric_limits<double>::infinity();
    for (double d = -o.max_offset_m; d <= o.max_offset_m + 1e-9; d += o.offset_step_m) {
      const Vec2 q = p + d * left;
      const double clear = body_clearance_in(scene, {q.x, q.y, heading}, o);
      // Room up to "enough", then the centre line: a small pull towards it.
      const double score = std::min(clear, o.enough_clearance_m) - 0.05 * std::abs(d);
      if (score > best_score) {
        best_score = score;
        offset[i] = d;
      }
    }
  }
  // Moving average, so the weaves are gentle enough to drive.
  const int half = std::max(1, static_cast<int>(std::lround(o.smoothing_m / o.spacing_m)));
  std::vector<double> smooth(n, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < n; ++i) {
      double sum = 0;
      int count = 0;
      for (int k = -half; k <= half; ++k) {
        const long j = static_cast<long>(i) + k;
        if (j < 0 || j >= static_cast<long>(n)) continue;
        sum += offset[static_cast<size_t>(j)];
        ++count;
      }
      smooth[i] = sum / count;
    }
    offset.swap(smooth);
  }
  std::vector<Vec2> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double s = std::min(centre.length(), i * o.spacing_m);
    const Vec2 t = centre.tangent(s);
    points.push_back(centre.at(s) + offset[i] * Vec2{-t.y, t.x});
  }
  return Path(std::move(points));
}

}  // namespace dome::sim::control
