#pragma once
// The corridor virtual environment of SPEC §5 (thesis section 4.2.2) as plain
// data: a black box 12.064 x 3.064 x 3.064 m, white square marks every 1.5 m
// along its length on eight lines, the wheelchair's own parts, and a camera
// 2 m from one end, on the centre line, at eye height, facing the other end.
//
// Frames. The *corridor frame* has its origin on the floor, on the centre
// line, at the near end wall (the one behind the camera): x right, y up,
// z towards the near end, so the corridor spans z in [-length, 0] and the
// camera looks along -z, like the dome frame (SPEC §2). The camera axes are the
// dome axes (SPEC §6 "camera axes = dome axes"), so the direction of a mark
// from the camera is simply `centre_m - camera_m` and its reference pixel
// (all settings zero) is the ideal pixel of that direction.
//
// This header is free of rendering and cheap to build: per-subject
// optimisation (issue 6) uses the marks as landmarks and the front end
// (issue 9) draws the same marks. The renderer is calib/corridor_render.h.
//
// Mark geometry. A mark on a flat surface (floor/ceiling centre line, walls at
// 1.2 m) is a square of side `mark_size_m` in that surface. A mark on an edge
// between a wall and the floor or ceiling is the same square folded over the
// edge: `mark_size_m` along the corridor, half of it on each surface, so its
// centre lies on the edge itself. Marks sit at z = -(first_mark_m + k*spacing)
// for every k that keeps the whole mark inside the corridor.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dome {

// The eight lines of marks (SPEC §5), in this order in CorridorScene::marks.
enum class MarkLine {
  kFloorLeft = 0,     // left wall / floor edge
  kFloorRight = 1,    // right wall / floor edge
  kCeilingLeft = 2,   // left wall / ceiling edge
  kCeilingRight = 3,  // right wall / ceiling edge
  kFloorCentre = 4,   // floor centre line
  kCeilingCentre = 5, // ceiling centre line
  kWallLeft = 6,      // left wall at wall_mark_height_m
  kWallRight = 7,     // right wall at wall_mark_height_m
};
constexpr int kMarkLineCount = 8;
const char* to_string(MarkLine line);

// An axis-aligned box in the corridor frame (metres): one part of the
// wheelchair.
struct CorridorBox {
  Eigen::Vector3d min_m;
  Eigen::Vector3d max_m;
};

struct CorridorOptions {
  double length_m = 12.064;            // along z; thesis 4.2.2 (12 m + the 6.4 cm "wall thickness")
  double width_m = 3.064;              // along x
  double height_m = 3.064;             // along y
  double mark_size_m = 0.10;           // side of a square mark
  double mark_spacing_m = 1.5;         // between marks along the corridor (thesis 4.2.2)
  // First mark's distance from the near end. SPEC §5 leaves it open; 1.4 m
  // is the middle of the layouts that agree with what the thesis reports of
  // its scene (60 marks in its richest frame, 3988 positions measured), see
  // docs/MARKS.md "Layout".
  double first_mark_m = 1.4;
  double wall_mark_height_m = 1.2;     // height of the wall lines (thesis 4.2.2)
  double camera_from_near_end_m = 2.0; // thesis 4.2.2: "placed 2 m from one end"
  double eye_height_m = 1.2;           // camera height above the floor (SPEC §5 default)
  bool wheelchair = true;              // armrests, front struts and footrest in view at the bottom
  // Every `broken_every`-th mark (by id, starting at id broken_first) is
  // crossed by a dark bar of width `broken_bar_m` through its centre,
  // across the corridor, as happens in real frames; 0 disables.
  int broken_every = 7;
  int broken_first = 3;
  double broken_bar_m = 0.008;

  // Throws InputError (field names as the CLI options) unless the sizes are
  // positive, the camera lies inside the corridor and marks fit.
  void validate(const std::string& field_prefix = "") const;
};

struct CorridorMark {
  int id = 0;                  // index in CorridorScene::marks (line-major: line * per_line + k)
  MarkLine line = MarkLine::kFloorCentre;
  int index_along = 0;         // k: 0 nearest the near end
  Eigen::Vector3d centre_m;    // corridor frame; on the edge for edge marks
  bool broken = false;         // crossed by a dark bar
};

struct CorridorScene {
  CorridorOptions options;
  Eigen::Vector3d camera_m;               // eye position, corridor frame
  std::vector<CorridorMark> marks;        // all marks, visible or not
  std::vector<CorridorBox> wheelchair;    // empty unless options.wheelchair
  int marks_per_line = 0;

  // Direction of a mark's centre from the camera, in camera = dome axes (not
  // normalised; its length is the distance in metres).
  Eigen::Vector3d camera_from_mark(const CorridorMark& mark) const { return mark.centre_m - camera_m; }
};

// Builds the scene (validates the options). No rendering, no allocation
// beyond the mark list: cheap enough to call per subject.
CorridorScene make_corridor_scene(const CorridorOptions& options = {});

}  // namespace dome
