#pragma once
// The path the autopilot follows: a world's centre line, resampled evenly
// and pushed sideways, sample by sample, to where the chair's body has the
// most room (cones, doors, the obstacle course of the training track sit on
// or beside the centre line), then smoothed. Arc length s runs from 0 at the
// first centre-line point.

#include <vector>

#include "sim2d/pose.h"
#include "sim2d/world.h"

namespace dome::sim::control {

struct PathOptions {
  double spacing_m = 0.1;            // between samples
  double max_offset_m = 0.6;         // furthest sideways from the centre line
  double offset_step_m = 0.05;       // offsets tried
  double enough_clearance_m = 0.45;  // more room than this is not worth leaving the centre line for
  double smoothing_m = 0.8;          // half-width of the moving average over the offsets
  double body_front_m = 0.95;        // chair body ahead of its origin (ChairParams::body_front_m)
  double body_back_m = 0.25;         // behind it
  double body_half_width_m = 0.32;

  // Throws InputError naming the field: every length positive and finite
  // (the offset limit and the clearance >= 0).
  void validate() const;
};

class Path {
 public:
  Path() = default;
  explicit Path(std::vector<Vec2> points);  // consecutive duplicates dropped

  const std::vector<Vec2>& points() const { return points_; }
  double length() const { return s_.empty() ? 0 : s_.back(); }
  bool empty() const { return points_.size() < 2; }
  // Point and unit tangent at arc length s (clamped to the ends). An empty
  // path answers its one point (or the origin), tangent +x, and projects
  // every point to s = 0.

  Vec2 at(double s) const;
  Vec2 tangent(double s) const;
  // Arc length of the point of the path nearest to p, searched within
  // [s_hint - back, s_hint + ahead] (so a serpentine's next lane is not
  // mistaken for this one); whole path when s_hint < 0.
  double project(Vec2 p, double s_hint = -1, double back = 2, double ahead = 4) const;
  // Signed distance of p from the path at arc length s: left of travel positive.
  double lateral(Vec2 p, double s) const;

 private:
  size_t segment(double s) const;
  std::vector<Vec2> points_;
  std::vector<double> s_;
};

// Distance from each point of the world to the nearest wall or obstacle,
// sampled on a grid once (negative inside obstacles, 0 outside the bounds),
// so that drivers can ask "how much room has the body here" cheaply.
class ClearanceMap {
 public:
  ClearanceMap() = default;
  ClearanceMap(const World& world, double cell_m = 0.05);
  double at(Vec2 p) const;  // nearest cell
  // Smallest clearance of points around the chair's body outline at `pose`.
  double body(const Pose2& pose, const PathOptions& options = {}) const;
  bool empty() const { return values_.empty(); }

 private:
  Vec2 origin_;
  double cell_ = 0.05;
  int nx_ = 0, ny_ = 0;
  std::vector<float> values_;
};

// Clearance of the chair's rectangular body, placed at `pose`, from the
// world's walls and obstacles (negative when overlapping).
double body_clearance(const World& world, const Pose2& pose, const PathOptions& options = {});

// The world's centre line pushed away from obstacles (see above). Throws
// InputError when the world has no centre line.
Path plan_path(const World& world, const PathOptions& options = {});

}  // namespace dome::sim::control
