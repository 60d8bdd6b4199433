#pragma once
// Synthetic cube faces for tests, demos and benchmarks (8-bit BGR):
// - smooth: each channel an affine function of the unit view direction, so
//   the picture is smooth across every face edge (a seam shows as a jump);
// - grid: white azimuth/elevation lines every `step_deg` on a face-coloured
//   ground, so orientation and sweet-spot movement can be seen by eye.

#include <opencv2/core.hpp>

#include "projection/cube_faces.h"

namespace dome {

// Channel k = 128 + 100 * (g_k . d) for fixed unit vectors g_k and the unit
// direction d (before rounding).
cv::Vec3d smooth_value(const Eigen::Vector3d& direction);
cv::Mat smooth_face(Face face, int n);
cv::Mat grid_face(Face face, int n, double step_deg = 10.0);

CubeFaces smooth_faces(int n);
CubeFaces grid_faces(int n, double step_deg = 10.0);

}  // namespace dome
