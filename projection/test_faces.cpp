#include "projection/test_faces.h"

#include <cmath>

#include "projection/angles.h"
#include "projection/ideal_lens.h"

namespace dome {
namespace {

const Eigen::Vector3d kGradient[3] = {Eigen::Vector3d(0.8, 0.2, -0.5).normalized(),
                                      Eigen::Vector3d(-0.3, 0.9, 0.2).normalized(),
                                      Eigen::Vector3d(0.1, -0.4, 0.9).normalized()};

// Ground colours (BGR) that tell the faces apart at a glance.
const cv::Vec3b kGround[kFaceCount] = {{60, 40, 40}, {40, 60, 40}, {40, 40, 60},
                                       {60, 60, 20}, {60, 20, 60}, {20, 60, 60}};

}  // namespace

cv::Vec3d smooth_value(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = direction.normalized();
  return {128.0 + 100.0 * kGradient[0].dot(d), 128.0 + 100.0 * kGradient[1].dot(d), 128.0 + 100.0 * kGradient[2].dot(d)};
}

cv::Mat smooth_face(Face face, int n) {
  cv::Mat m(n, n, CV_8UC3);
  for (int j = 0; j < n; ++j) {
    auto* row = m.ptr<cv::Vec3b>(j);
    for (int i = 0; i < n; ++i) {
      const cv::Vec3d v = smooth_value(direction_from_face(face, i + 0.5, j + 0.5, n));
      for (int k = 0; k < 3; ++k) row[i][k] = cv::saturate_cast<uint8_t>(v[k]);
    }
  }
  return m;
}

cv::Mat grid_face(Face face, int n, double step_deg) {
  cv::Mat m(n, n, CV_8UC3);
  const double step = step_deg * kPi / 180.0;
  // Line half-width: about one texel in angle at this face size.
  const double half_width = 1.0 / n;
  for (int j = 0; j < n; ++j) {
    auto* row = m.ptr<cv::Vec3b>(j);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = direction_from_face(face, i + 0.5, j + 0.5, n).normalized();
      const AzimuthElevation a = azel_from_direction(d);
      const double ce = std::cos(a.elevation);
      const double da = std::abs(std::remainder(a.azimuth, step)) * ce;  // angular distance to a meridian
      const double de = std::abs(std::remainder(a.elevation, step));
      row[i] = (da < half_width || de < half_width) ? cv::Vec3b(255, 255, 255) : kGround[static_cast<int>(face)];
    }
  }
  return m;
}

CubeFaces smooth_faces(int n) {
  CubeFaces faces(n, CV_8UC3);
  for (Face f : kAllFaces) faces.set(f, smooth_face(f, n));
  return faces;
}

CubeFaces grid_faces(int n, double step_deg) {
  CubeFaces faces(n, CV_8UC3);
  for (Face f : kAllFaces) faces.set(f, grid_face(f, n, step_deg));
  return faces;
}

}  // namespace dome
