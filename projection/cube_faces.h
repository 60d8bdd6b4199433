#pragma once
// Cube faces (SPEC §7): six square 90-degree pinhole images named by the
// direction they look in, held in one padded atlas so that a frame can be
// stitched with a single cv::remap and sampled across face edges without a
// seam.
//
// Face axes (forward f, right r, up u; r x u = -f as for an OpenGL camera):
//   front -z (+x, +y)   right +x (+z, +y)   left -x (-z, +y)
//   back  +z (-x, +y)   top   +y (+x, +z)   bottom -y (+x, -z)
// Continuous face coordinates (x, y) in [0, n]^2, origin at the top-left
// corner of the top-left texel, y down (the frame convention of SPEC §2):
// (x, y) looks along f + (2x/n - 1) r + (1 - 2y/n) u. SPEC §7 writes this
// with (i, j) for the texel; we read (i, j) as continuous coordinates, so the
// centre of texel (i, j) is (i + 0.5, j + 0.5) and looks along
// f + ((2i + 1)/n - 1) r + (1 - (2j + 1)/n) u: the face is symmetric about
// its axis and the n texels tile it exactly.
//
// Atlas: 3 x 2 tiles of (n + 2)^2 texels (front, right, left / back, top,
// bottom); each face is the interior n x n ROI of its tile, and the one-texel
// ring around it is refreshed from the neighbouring faces before each frame
// (refresh_borders), so bilinear sampling within half a texel of an edge
// reads the right neighbour. A renderer can draw straight into face().

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dome {

enum class Face : int { kFront = 0, kRight = 1, kLeft = 2, kBack = 3, kTop = 4, kBottom = 5 };
constexpr int kFaceCount = 6;

constexpr std::array<Face, kFaceCount> kAllFaces = {Face::kFront, Face::kRight, Face::kLeft,
                                                    Face::kBack,  Face::kTop,   Face::kBottom};

// "front", "right", ... (the file stems of SPEC §11).
const char* face_name(Face face);
std::optional<Face> face_from_name(std::string_view name);

struct FaceAxes {
  Eigen::Vector3d forward, right, up;
};
// SPEC §7's table.
const FaceAxes& face_axes(Face face);

// Direction (not unit) of continuous face coordinates (x, y) of an n x n face.
inline Eigen::Vector3d direction_from_face(Face face, double x, double y, int n) {
  const FaceAxes& a = face_axes(face);
  return a.forward + (2.0 * x / n - 1.0) * a.right + (1.0 - 2.0 * y / n) * a.up;
}

struct FaceCoordinates {
  Face face = Face::kFront;
  double x = 0.0;  // continuous face coordinates in [0, n]
  double y = 0.0;
};

// The face a direction falls on (the one whose forward axis has the largest
// component; on an edge the z faces win over the x faces, and both over the y
// faces) and where. `d` need not
// be unit length but must not be zero.
inline FaceCoordinates face_from_direction(const Eigen::Vector3d& d, int n) {
  const double ax = std::abs(d.x()), ay = std::abs(d.y()), az = std::abs(d.z());
  Face face;
  double a, b, m;  // a along r, b along u, m along f (m > 0)
  if (az >= ax && az >= ay) {
    if (d.z() <= 0) {
      face = Face::kFront, m = -d.z(), a = d.x(), b = d.y();
    } else {
      face = Face::kBack, m = d.z(), a = -d.x(), b = d.y();
    }
  } else if (ax >= ay) {
    if (d.x() > 0) {
      face = Face::kRight, m = d.x(), a = d.z(), b = d.y();
    } else {
      face = Face::kLeft, m = -d.x(), a = -d.z(), b = d.y();
    }
  } else if (d.y() > 0) {
    face = Face::kTop, m = d.y(), a = d.x(), b = d.z();
  } else {
    face = Face::kBottom, m = -d.y(), a = d.x(), b = -d.z();
  }
  const double half = 0.5 * n;
  return {face, half * (1.0 + a / m), half * (1.0 - b / m)};
}

class CubeFaces {
 public:
  // Empty faces (none present) of n x n texels. `type` is CV_8UC3, CV_8UC4,
  // CV_16UC3 or CV_16UC4 (OpenCV channel order, BGR[A]). Throws InputError
  // for other types or n outside [1, 8192].
  CubeFaces(int face_px, int type);

  int face_px() const { return n_; }
  int type() const { return atlas_.type(); }
  bool has(Face f) const { return present_[static_cast<int>(f)]; }
  int count() const;

  // The n x n interior of a face's tile (a view into the atlas). draw()
  // marks the face present, for a renderer that draws straight into it.
  cv::Mat draw(Face f);
  cv::Mat face(Face f) const;
  // Copies `image` (n x n, 8- or 16-bit, 1, 3 or 4 channels) into face f,
  // converting channels and depth to the atlas's; marks it present.
  void set(Face f, const cv::Mat& image);
  void remove(Face f) { present_[static_cast<int>(f)] = false; }

  const cv::Mat& atlas() const { return atlas_; }
  // Atlas position of the top-left corner of face f's texel (0, 0).
  static cv::Point origin(Face f, int n) {
    const int i = static_cast<int>(f);
    return {(i % 3) * (n + 2) + 1, (i / 3) * (n + 2) + 1};
  }
  static cv::Size atlas_size(int n) { return {3 * (n + 2), 2 * (n + 2)}; }

  // Fills missing faces (and their rings) with `background` (atlas units and
  // channel order), then sets every face's one-texel ring to the bilinear
  // sample of the neighbouring face in the ring texel's own direction. Cost:
  // about 4(n + 1) x 6 texels, a few tens of microseconds at n = 512.
  void refresh_borders(const cv::Scalar& background);

 private:
  struct BorderTap {
    int dst;                         // element offset of the ring texel in the atlas
    std::array<int, 4> src;          // element offsets of the 4 source texels
    std::array<uint32_t, 4> weight;  // fixed point, sum 1 << 15
  };
  template <typename T>
  void apply_taps(Face f);

  int n_;
  cv::Mat atlas_;
  std::array<bool, kFaceCount> present_{};
  std::array<std::vector<BorderTap>, kFaceCount> taps_;  // per face, built once
};

// Reads a folder of face images: every file whose stem is a face name
// (front.png, left.png, ...; any format cv::imread reads) and only those
// image files. Throws InputError naming the file for: a missing or
// unreadable folder, no face files, a file named like an image whose stem is
// not a face name, an unreadable or non-image file, a face that is not
// square, faces of different sizes, sizes outside [1, 8192], and bit depths
// other than 8 or 16. RGBA if any face has alpha, else RGB; 16-bit if any
// face is 16-bit.
CubeFaces load_cube_faces(const std::string& folder);

// Writes the present faces as <folder>/<name>.png (atomically, 8- or 16-bit
// as the atlas is).
void save_cube_faces(const CubeFaces& faces, const std::string& folder);

}  // namespace dome
