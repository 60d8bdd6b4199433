#include "projection/direction_code.h"

#include <cmath>

namespace dome {
namespace {

inline uint16_t encode(double c) { return static_cast<uint16_t>(std::lround((c + 1.0) * 0.5 * 65535.0)); }

}  // namespace

cv::Mat direction_face(Face face, int n) {
  cv::Mat m(n, n, CV_16UC4);
  for (int j = 0; j < n; ++j) {
    auto* row = m.ptr<cv::Vec<uint16_t, 4>>(j);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = direction_from_face(face, i + 0.5, j + 0.5, n).normalized();
      row[i] = {encode(d.x()), encode(d.y()), encode(d.z()), 65535};
    }
  }
  return m;
}

CubeFaces direction_faces(int n, const std::vector<Face>& which) {
  CubeFaces faces(n, CV_16UC4);
  for (Face f : which) faces.set(f, direction_face(f, n));
  return faces;
}

std::optional<Eigen::Vector3d> decode_direction(const cv::Vec<uint16_t, 4>& t) {
  if (t[3] < 32768) return std::nullopt;
  const Eigen::Vector3d d(t[0] / 65535.0 * 2.0 - 1.0, t[1] / 65535.0 * 2.0 - 1.0, t[2] / 65535.0 * 2.0 - 1.0);
  const double len = d.norm();
  if (!(len > 0.5)) return std::nullopt;  // not a code (a unit vector decodes to length ~1)
  return d / len;
}

double direction_code_bound(int n, Interpolation interpolation) {
  const double position_texels =
      interpolation == Interpolation::kBilinear ? std::sqrt(2.0) / 64.0 : std::sqrt(2.0) / 2.0;
  const double texel_rad = 2.0 / n;
  const double quantisation = 2.0 * std::sqrt(3.0) / 65535.0;
  const double second_order = texel_rad * texel_rad / 8.0;
  return position_texels * texel_rad + quantisation + second_order;
}

}  // namespace dome
