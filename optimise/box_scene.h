#pragma once
// The boxes of the size and distance study (SPEC §8, thesis section 4.5,
// Fig. 4.18): axis-aligned boxes on the corridor floor, placed relative to
// the observer. Box coordinates: x right of the observer, y up from the
// floor, forward distance ahead of the observer; in the dome frame a point
// at forward distance f has z = -f (the observer looks along -z).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "optimise/size_distance.h"

namespace dome {

struct SceneBox {
  std::string name;
  double left_x_m = 0.0;            // x of the left face
  double bottom_y_m = 0.0;          // height of the bottom face above the floor
  double front_distance_m = 1.0;    // forward distance d of the front face (the thesis's d)
  double width_m = 1.0;             // along x
  double height_m = 1.0;            // along y
  double length_m = 1.0;            // along the view direction
};

// The thesis's two boxes (SPEC §8): box 1 1.024 wide x 0.200 high x 0.512
// long at d = 1.874 m, centred ahead; box 2 1 x 1 x 1 at d = 5.880 m, to the
// left (its right face in view), with its top 0.2 m below a 1.2 m eye,
// where the length equation is ill-conditioned. The thesis gives sizes and
// distances only; the lateral places are ours.
std::vector<SceneBox> thesis_boxes();

// Corner positions relative to the eye (eye at eye_height_m above the
// floor), dome axes, in the BoxCorner order of size_distance.h.
std::array<Eigen::Vector3d, kBoxCorners> box_corners_from_eye(const SceneBox& box, double eye_height_m);

// Which corners of scene[index] the eye sees: the straight line to the corner
// passes through no box (the box itself included).
std::array<bool, kBoxCorners> visible_corners(const std::vector<SceneBox>& scene, size_t index,
                                              double eye_height_m);

// The exact corner angles of the visible corners (what a perfect display shows).
BoxCorners exact_corner_angles(const std::vector<SceneBox>& scene, size_t index, double eye_height_m);

}  // namespace dome
