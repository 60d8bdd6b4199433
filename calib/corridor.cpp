#include "calib/corridor.h"

#include <cmath>

#include "projection/core/error.h"
#include "projection/core/names.h"

namespace dome {

const char* to_string(MarkLine line) {
  static constexpr EnumNames<MarkLine, kMarkLineCount> kNames = {
      {{MarkLine::kFloorLeft, "floor_left"},
       {MarkLine::kFloorRight, "floor_right"},
       {MarkLine::kCeilingLeft, "ceiling_left"},
       {MarkLine::kCeilingRight, "ceiling_right"},
       {MarkLine::kFloorCentre, "floor_centre"},
       {MarkLine::kCeilingCentre, "ceiling_centre"},
       {MarkLine::kWallLeft, "wall_left"},
       {MarkLine::kWallRight, "wall_right"}}};
  return name_of(kNames, line);
}

void CorridorOptions::validate(const std::string& p) const {
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) throw InputError("", 0, p + name, "must be a positive number");
  };
  positive(length_m, "length_m");
  positive(width_m, "width_m");
  positive(height_m, "height_m");
  positive(mark_size_m, "mark_size_m");
  positive(mark_spacing_m, "mark_spacing_m");
  if (!(std::isfinite(eye_height_m) && eye_height_m > 0.0 && eye_height_m < height_m)) {
    throw InputError("", 0, p + "eye_height_m",
                     "must lie between the floor and the ceiling (0 < h < height_m)");
  }
  if (!(std::isfinite(camera_from_near_end_m) && camera_from_near_end_m > 0.0 &&
        camera_from_near_end_m < length_m)) {
    throw InputError("", 0, p + "camera_from_near_end_m", "must lie inside the corridor (0 < d < length_m)");
  }
  if (!(std::isfinite(first_mark_m) && first_mark_m >= mark_size_m / 2 &&
        first_mark_m <= length_m - mark_size_m / 2)) {
    throw InputError("", 0, p + "first_mark_m", "the first mark must fit inside the corridor");
  }
  if (!(std::isfinite(wall_mark_height_m) && wall_mark_height_m > mark_size_m / 2 &&
        wall_mark_height_m < height_m - mark_size_m / 2)) {
    throw InputError("", 0, p + "wall_mark_height_m", "wall marks must fit between floor and ceiling");
  }
  if (mark_size_m >= width_m / 2 || mark_size_m >= height_m / 2) {
    throw InputError("", 0, p + "mark_size_m",
                     "marks must be smaller than half the corridor's width and height");
  }
  if (broken_every < 0 || broken_first < 0) throw InputError("", 0, p + "broken_every", "must be >= 0");
  if (!(std::isfinite(broken_bar_m) && broken_bar_m >= 0.0 && broken_bar_m < mark_size_m / 2)) {
    throw InputError("", 0, p + "broken_bar_m", "must be >= 0 and below half the mark size");
  }
}

namespace {

Eigen::Vector3d line_point(const CorridorOptions& o, MarkLine line) {
  const double hw = o.width_m / 2;
  switch (line) {
    case MarkLine::kFloorLeft:
      return {-hw, 0.0, 0.0};
    case MarkLine::kFloorRight:
      return {hw, 0.0, 0.0};
    case MarkLine::kCeilingLeft:
      return {-hw, o.height_m, 0.0};
    case MarkLine::kCeilingRight:
      return {hw, o.height_m, 0.0};
    case MarkLine::kFloorCentre:
      return {0.0, 0.0, 0.0};
    case MarkLine::kCeilingCentre:
      return {0.0, o.height_m, 0.0};
    case MarkLine::kWallLeft:
      return {-hw, o.wall_mark_height_m, 0.0};
    case MarkLine::kWallRight:
      return {hw, o.wall_mark_height_m, 0.0};
  }
  return {0.0, 0.0, 0.0};
}

// The wheelchair's parts that a camera at the occupant's eye sees (thesis
// Fig. 4.4a: armrests and footrest at the bottom of the frame). Positions
// relative to the chair: x across, up from the floor, "ahead" of the eye.
// All parts touch, so the chair is one region in every frame.
std::vector<CorridorBox> wheelchair_boxes(const Eigen::Vector3d& camera) {
  const double z0 = camera.z();
  auto box = [&](double x0, double x1, double y0, double y1, double ahead0, double ahead1) {
    return CorridorBox{{x0, y0, z0 - ahead1}, {x1, y1, z0 - ahead0}};
  };
  return {
      box(-0.33, -0.25, 0.70, 0.76, -0.40, 0.55),  // left armrest, from behind the eye to its front
      box(0.25, 0.33, 0.70, 0.76, -0.40, 0.55),    // right armrest
      box(-0.30, -0.25, 0.08, 0.76, 0.48, 0.55),   // left front strut, armrest down to the footrest
      box(0.25, 0.30, 0.08, 0.76, 0.48, 0.55),     // right front strut
      box(-0.30, 0.30, 0.08, 0.30, 0.48, 0.95),    // footrest with the feet on it
  };
}

}  // namespace

CorridorScene make_corridor_scene(const CorridorOptions& options) {
  options.validate();
  CorridorScene scene;
  scene.options = options;
  scene.camera_m = {0.0, options.eye_height_m, -options.camera_from_near_end_m};
  const double last = options.length_m - options.mark_size_m / 2;
  scene.marks_per_line =
      1 + static_cast<int>(std::floor((last - options.first_mark_m) / options.mark_spacing_m + 1e-9));
  for (int l = 0; l < kMarkLineCount; ++l) {
    const MarkLine line = static_cast<MarkLine>(l);
    const Eigen::Vector3d base = line_point(options, line);
    for (int k = 0; k < scene.marks_per_line; ++k) {
      CorridorMark m;
      m.id = static_cast<int>(scene.marks.size());
      m.line = line;
      m.index_along = k;
      m.centre_m = base + Eigen::Vector3d(0.0, 0.0, -(options.first_mark_m + k * options.mark_spacing_m));
      m.broken = options.broken_every > 0 && options.broken_bar_m > 0.0 && m.id >= options.broken_first &&
                 (m.id - options.broken_first) % options.broken_every == 0;
      scene.marks.push_back(m);
    }
  }
  if (options.wheelchair) scene.wheelchair = wheelchair_boxes(scene.camera_m);
  return scene;
}

}  // namespace dome
