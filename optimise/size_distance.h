#pragma once
// Size and distance from the corner angles of a box (SPEC §8, thesis
// section 4.5, eqs. 4.9-4.12), both ways: each edge's length given the
// front face's distance, and each face's distance given the box's size.
//
// A corner at (x, y, -f) from the observer (f the forward distance) is seen at
// azimuth g and elevation e with tan g = x / f and tan e = y cos g / f
// (eq. 4.9), so x = f tan g and y = f tan e / cos g. Every edge joins two
// corners that share two of x, y, f, which gives one equation per edge.
//
// Corners are named as in thesis Fig. 4.19: F/R (front/rear face), L/R
// (left/right), T/B (top/bottom). Edges are named by the corners they join
// with a '*' for the letter that varies: "FL*" (height), "*LT" (length),
// "F*T" (width).
//
// Conditioning: the length equation (4.11) divides by tan of the rear
// corner's elevation, so an edge whose corners sit near the observer's eye
// height turns a small angle error into a large length error (the thesis's
// one large error, Table 4.1). Every estimate carries its sensitivity to
// angle errors and a flag when that sensitivity is too large to trust.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "projection/angles.h"

namespace dome {

constexpr int kBoxCorners = 8;
// Corner indices, in the order of the CSV example and the tables.
enum BoxCorner : int { kFLT = 0, kFLB, kFRT, kFRB, kRLT, kRLB, kRRT, kRRB };
const char* corner_name(int corner);
// "FLT" -> kFLT; nothing for an unknown name.
std::optional<int> corner_from_name(const std::string& name);

// Observation angles of a box's corners (radians); a corner that was not
// seen has none.
struct BoxCorners {
  std::array<std::optional<AzimuthElevation>, kBoxCorners> angles;
};

enum class EdgeKind { kHeight, kLength, kWidth };
const char* edge_kind_name(EdgeKind kind);  // "height", "length", "width"

// The twelve edges: corners a and b; a is the top, front or left corner.
struct BoxEdge {
  const char* name;
  EdgeKind kind;
  int a;
  int b;
  bool rear_face;  // on the rear face (heights and widths); lengths join both faces
};
const std::array<BoxEdge, 12>& box_edges();

struct SizeOptions {
  // Angle error (radians, per corner angle) against which each estimate's
  // sensitivity is judged; 1 mrad is a third of a pixel of the default frame.
  double angle_sigma_rad = 1e-3;
  // An estimate is ill-conditioned when angle errors of angle_sigma_rad move
  // it (root sum of squares over its four angles) by more than this fraction
  // of its value.
  double max_relative_sensitivity = 0.05;

  void validate() const;  // throws InputError naming the field: both positive and finite
};

struct EdgeEstimate {
  std::string edge;  // "FL*", ...
  EdgeKind kind = EdgeKind::kHeight;
  bool rear_face = false;
  double length_m = 0.0;       // estimated (size mode) or given (distance mode)
  double distance_m = 0.0;     // forward distance of the edge's face: given (size mode) or estimated
                               // (distance mode); for a length edge, the front face's
  double sensitivity_m = 0.0;  // change of the estimate for angle errors of angle_sigma_rad (RSS)
  bool ill_conditioned = false;
};

// The closed forms, for corners seen at the given angles (radians).
// eq. 4.10: height of a vertical edge on a face at forward distance f.
double height_from_angles(double face_distance_m, const AzimuthElevation& top,
                          const AzimuthElevation& bottom);
// eq. 4.11: length of a depth edge from the front face's distance d.
double length_from_angles(double front_distance_m, const AzimuthElevation& front,
                          const AzimuthElevation& rear);
// eq. 4.12: width of a horizontal edge on a face at forward distance f.
double width_from_angles(double face_distance_m, const AzimuthElevation& left, const AzimuthElevation& right);
// The same equations solved for the distance given the edge's length.
double distance_from_height(double height_m, const AzimuthElevation& top, const AzimuthElevation& bottom);
double front_distance_from_length(double length_m, const AzimuthElevation& front,
                                  const AzimuthElevation& rear);
double distance_from_width(double width_m, const AzimuthElevation& left, const AzimuthElevation& right);

// Size mode (Table 4.1): every edge whose two corners were seen, given the
// front face's forward distance. Rear-face heights and widths need the rear
// face's distance d + l: l is the mean of the well-conditioned length
// estimates (of all of them if none is well-conditioned); without any length
// edge the rear face cannot be sized and its edges are left out.
// Throws InputError (field "corners") when no edge has both corners.
std::vector<EdgeEstimate> estimate_sizes(const BoxCorners& corners, double front_distance_m,
                                         const SizeOptions& options = {});

// Distance mode (Table 4.2): for every edge whose two corners were seen, the
// distance of its face given the box's width, height and length (a length
// edge gives the front face's distance). Throws InputError as above.
std::vector<EdgeEstimate> estimate_distances(const BoxCorners& corners, double width_m, double height_m,
                                             double length_m, const SizeOptions& options = {});

// Reads `corner,azimuth_deg,elevation_deg` (degrees, SPEC §2 sense). Throws
// InputError naming file, line and field for an unknown or repeated corner,
// and for a corner that cannot be seen (|azimuth| or |elevation| >= 90
// degrees: not ahead of the observer, where eq. 4.9 has no meaning).
BoxCorners read_corner_csv(const std::string& path);

}  // namespace dome
