#pragma once
// Direction-coded cube faces: every texel stores its own unit view
// direction, so a stitched frame can be checked pixel by pixel against the
// ViewMap it was built from (and a face that was swapped, flipped or turned
// shows at once).
//
// Code: 16-bit BGRA texel (OpenCV channel order) with channel k = round((d_k
// + 1) / 2 * 65535) for d = (x, y, z), the unit direction of the texel
// centre in the dome frame, and alpha 65535. Bilinear interpolation of the
// code is interpolation of unit vectors: decoding normalises, so the decoded
// direction is the true one to second order in the texel angle.
//
// Error bound of a stitched, decoded direction against the exact one
// (direction_code_bound): the remap rounds sample positions to 1/32 texel
// (at most sqrt(2)/64 texel off), nearest to the closest texel (at most
// sqrt(2)/2); one texel spans at most 2/n rad (d atan(a)/da <= 1 over
// a in [-1, 1] on n texels); the code and the remapped output are each
// rounded to 1/65535 per component (at most sqrt(3)/65535 rad each); the
// second-order term (texel angle)^2 / 8 is below 1e-5 rad for n >= 64.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "projection/cube_faces.h"
#include "projection/stitcher.h"

namespace dome {

// One n x n direction-coded face, CV_16UC4.
cv::Mat direction_face(Face face, int n);
// Direction-coded faces (CV_16UC4) for the given faces (default: all six).
CubeFaces direction_faces(int n, const std::vector<Face>& which = {kAllFaces.begin(), kAllFaces.end()});

// Unit direction of a coded texel, or nothing when its alpha is below half
// (background, e.g. StitchOptions::background_rgba with alpha 0).
std::optional<Eigen::Vector3d> decode_direction(const cv::Vec<uint16_t, 4>& texel);

// The bound stated above, in radians, for faces of n texels.
double direction_code_bound(int n, Interpolation interpolation);

}  // namespace dome
