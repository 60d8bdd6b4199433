#include "optimise/box_scene.h"

#include <algorithm>
#include <cmath>

namespace dome {
namespace {

// Does the segment eye -> p (eye at the origin) pass through the open box
// [lo, hi] before reaching p? Slab test on t in (0, 1 - eps).
bool blocks(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  double t0 = 0.0, t1 = 1.0 - 1e-9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[k]) < 1e-15) {
      if (0.0 <= lo[k] || 0.0 >= hi[k]) return false;
      continue;
    }
    double a = lo[k] / p[k], b = hi[k] / p[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 >= t1) return false;
  }
  // Shrink the box a little so that grazing along a face does not count.
  return t1 - t0 > 1e-9;
}

}  // namespace

std::vector<SceneBox> thesis_boxes() {
  return {
      {"box 1", -0.512, 0.0, 1.874, 1.024, 0.200, 0.512},  // SPEC §8
      {"box 2", -1.400, 0.0, 5.880, 1.000, 1.000, 1.000},  // SPEC §8
  };
}

std::array<Eigen::Vector3d, kBoxCorners> box_corners_from_eye(const SceneBox& b, double eye_height_m) {
  std::array<Eigen::Vector3d, kBoxCorners> out;
  for (int c = 0; c < kBoxCorners; ++c) {
    const std::string n = corner_name(c);
    const double f = b.front_distance_m + (n[0] == 'R' ? b.length_m : 0.0);
    const double x = b.left_x_m + (n[1] == 'R' ? b.width_m : 0.0);
    const double y = b.bottom_y_m + (n[2] == 'T' ? b.height_m : 0.0);
    out[c] = Eigen::Vector3d(x, y - eye_height_m, -f);
  }
  return out;
}

std::array<bool, kBoxCorners> visible_corners(const std::vector<SceneBox>& scene, size_t index,
                                              double eye_height_m) {
  const auto corners = box_corners_from_eye(scene[index], eye_height_m);
  std::array<bool, kBoxCorners> seen{};
  for (int c = 0; c < kBoxCorners; ++c) {
    seen[c] = corners[c].z() < 0.0;
    for (const auto& other : scene) {
      if (!seen[c]) break;
      const auto oc = box_corners_from_eye(other, eye_height_m);
      // kRLB holds the largest f, smallest x and y; kFRT the smallest f, largest x and y.
      const Eigen::Vector3d lo(oc[kFLB].x(), oc[kFLB].y(), oc[kRLB].z());
      const Eigen::Vector3d hi(oc[kFRT].x(), oc[kFRT].y(), oc[kFRT].z());
      if (blocks(lo, hi, corners[c])) seen[c] = false;
    }
  }
  return seen;
}

BoxCorners exact_corner_angles(const std::vector<SceneBox>& scene, size_t index, double eye_height_m) {
  const auto corners = box_corners_from_eye(scene[index], eye_height_m);
  const auto seen = visible_corners(scene, index, eye_height_m);
  BoxCorners out;
  for (int c = 0; c < kBoxCorners; ++c) {
    if (seen[c]) out.angles[c] = azel_from_direction(corners[c]);
  }
  return out;
}

}  // namespace dome
