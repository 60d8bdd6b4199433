#pragma once
// The grid frames projected for a survey (thesis Fig. 4.10): two
// complementary grids, green on black (green: the middle of the spectrum, to
// avoid the chromatic aberration the thesis saw with white). Grid 0 has lines
// through the image-circle centre every `spacing_px`; grid 1 is offset by half
// a spacing, so together they sample the frame twice as densely.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "projection/frame_geometry.h"

namespace dome {

struct GridOptions {
  int spacing_px = 64;    // distance between grid lines
  int line_width_px = 2;  // drawn line width (centred on the line)
  double max_rho = 0.98;  // intersections at most this far out (normalised radius)

  void validate() const;  // throws InputError naming the field: spacing >= 4, width >= 1, 0 < max_rho <= 1
};

// Intersection pixels of grid `which` (0 or 1) inside the image circle
// (rho <= max_rho) and the frame, row by row from the top.
std::vector<Eigen::Vector2d> grid_intersections(const FrameGeometry& frame, int which,
                                                const GridOptions& options = {});

// The frame to project: green lines on black inside the image circle (CV_8UC3, BGR).
cv::Mat grid_frame(const FrameGeometry& frame, int which, const GridOptions& options = {});

// CSV text "x_px,y_px" of the intersections (what the surveyor reads, in order).
std::string grid_intersections_csv(const std::vector<Eigen::Vector2d>& points);

}  // namespace dome
