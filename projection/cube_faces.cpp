#include "projection/cube_faces.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "projection/core/atomic_file.h"
#include "projection/core/error.h"
#include "projection/image_file.h"

namespace dome {
namespace {

constexpr int kMaxFacePx = 8192;
constexpr const char* kNames[kFaceCount] = {"front", "right", "left", "back", "top", "bottom"};

// SPEC §7's table, in kAllFaces order.
const FaceAxes kAxes[kFaceCount] = {
    {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}},   // front
    {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},    // right
    {{-1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  // left
    {{0, 0, 1}, {-1, 0, 0}, {0, 1, 0}},   // back
    {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},    // top
    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},  // bottom
};

std::string describe_type(const cv::Mat& m) {
  const int depth = m.depth();
  const char* d = depth == CV_8U    ? "8-bit"
                  : depth == CV_16U ? "16-bit"
                  : depth == CV_32F ? "32-bit float"
                                    : "unusual";
  return std::string(d) + ", " + std::to_string(m.channels()) + " channel(s)";
}

// Converts an 8/16-bit, 1/3/4-channel image to `type` (same size).
cv::Mat convert_to(const cv::Mat& image, int type) {
  cv::Mat m = image;
  const int want_channels = CV_MAT_CN(type);
  if (m.channels() != want_channels) {
    cv::Mat c;
    if (m.channels() == 1) {
      cv::cvtColor(m, c, want_channels == 4 ? cv::COLOR_GRAY2BGRA : cv::COLOR_GRAY2BGR);
    } else if (m.channels() == 3) {
      cv::cvtColor(m, c, cv::COLOR_BGR2BGRA);  // alpha = full scale of the depth
    } else {
      cv::cvtColor(m, c, cv::COLOR_BGRA2BGR);
    }
    m = c;
  }
  if (m.depth() != CV_MAT_DEPTH(type)) {
    cv::Mat c;
    m.convertTo(c, type, m.depth() == CV_8U ? 257.0 : 1.0 / 257.0);
    m = c;
  }
  return m;
}

}  // namespace

const char* face_name(Face face) { return kNames[static_cast<int>(face)]; }

std::optional<Face> face_from_name(std::string_view name) {
  for (Face f : kAllFaces) {
    if (name == kNames[static_cast<int>(f)]) return f;
  }
  return std::nullopt;
}

const FaceAxes& face_axes(Face face) { return kAxes[static_cast<int>(face)]; }

CubeFaces::CubeFaces(int face_px, int type) : n_(face_px) {
  if (face_px < 1 || face_px > kMaxFacePx) {
    throw InputError(
        "", 0, "faces",
        "face size " + std::to_string(face_px) + " is outside [1, " + std::to_string(kMaxFacePx) + "]");
  }
  if (type != CV_8UC3 && type != CV_8UC4 && type != CV_16UC3 && type != CV_16UC4) {
    throw InputError("", 0, "faces", "cube faces must be 8- or 16-bit RGB or RGBA");
  }
  atlas_ = cv::Mat::zeros(atlas_size(n_), type);
  const int channels = atlas_.channels();
  const int row = atlas_.cols * channels;
  const int n = n_;
  for (Face a : kAllFaces) {
    const cv::Point oa = origin(a, n);
    auto& taps = taps_[static_cast<int>(a)];
    for (int by = -1; by <= n; ++by) {
      for (int bx = -1; bx <= n; ++bx) {
        if (bx >= 0 && bx < n && by >= 0 && by < n) continue;  // interior
        // The ring texel's centre lies outside face a, so its direction
        // falls on a neighbour (never on a itself).
        const FaceCoordinates c = face_from_direction(direction_from_face(a, bx + 0.5, by + 0.5, n), n);
        const cv::Point ob = origin(c.face, n);
        // Texel-centre coordinates on the neighbour, clamped to its texels.
        const double tx = std::clamp(c.x - 0.5, 0.0, n - 1.0);
        const double ty = std::clamp(c.y - 0.5, 0.0, n - 1.0);
        const int x0 = std::min(static_cast<int>(tx), std::max(n - 2, 0));
        const int y0 = std::min(static_cast<int>(ty), std::max(n - 2, 0));
        const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
        const double fx = tx - x0, fy = ty - y0;
        BorderTap t;
        t.dst = (oa.y + by) * row + (oa.x + bx) * channels;
        auto at = [&](int x, int y) { return (ob.y + y) * row + (ob.x + x) * channels; };
        t.src = {at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1)};
        const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
        uint32_t sum = 0;
        for (int k = 0; k < 3; ++k) {
          t.weight[k] = static_cast<uint32_t>(std::lround(w[k] * 32768.0));
          sum += t.weight[k];
        }
        t.weight[3] = 32768u - std::min(sum, 32768u);
        taps.push_back(t);
      }
    }
  }
}

int CubeFaces::count() const { return static_cast<int>(std::count(present_.begin(), present_.end(), true)); }

cv::Mat CubeFaces::draw(Face f) {
  present_[static_cast<int>(f)] = true;
  const cv::Point o = origin(f, n_);
  return atlas_(cv::Rect(o.x, o.y, n_, n_));
}

cv::Mat CubeFaces::face(Face f) const {
  const cv::Point o = origin(f, n_);
  return atlas_(cv::Rect(o.x, o.y, n_, n_));
}

void CubeFaces::set(Face f, const cv::Mat& image) {
  if (image.rows != n_ || image.cols != n_) {
    throw InputError("", 0, face_name(f),
                     "face is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                         ", expected " + std::to_string(n_) + " x " + std::to_string(n_));
  }
  if ((image.depth() != CV_8U && image.depth() != CV_16U) ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw InputError(
        "", 0, face_name(f),
        "face is " + describe_type(image) + "; cube faces must be 8- or 16-bit grey, RGB or RGBA");
  }
  cv::Mat target = draw(f);
  convert_to(image, atlas_.type()).copyTo(target);
}

template <typename T>
void CubeFaces::apply_taps(Face f) {
  T* base = atlas_.ptr<T>();
  const int channels = atlas_.channels();
  for (const BorderTap& t : taps_[static_cast<int>(f)]) {
    for (int c = 0; c < channels; ++c) {
      const uint32_t acc = t.weight[0] * base[t.src[0] + c] + t.weight[1] * base[t.src[1] + c] +
                           t.weight[2] * base[t.src[2] + c] + t.weight[3] * base[t.src[3] + c];
      base[t.dst + c] = static_cast<T>((acc + (1u << 14)) >> 15);
    }
  }
}

void CubeFaces::refresh_borders(const cv::Scalar& background) {
  for (Face f : kAllFaces) {
    if (has(f)) continue;
    const cv::Point o = origin(f, n_);
    atlas_(cv::Rect(o.x - 1, o.y - 1, n_ + 2, n_ + 2)).setTo(background);
  }
  for (Face f : kAllFaces) {
    if (!has(f)) continue;
    if (atlas_.depth() == CV_8U) {
      apply_taps<uint8_t>(f);
    } else {
      apply_taps<uint16_t>(f);
    }
  }
}

CubeFaces load_cube_faces(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw InputError(folder, 0, "", "not a folder (give the folder that holds front.png, left.png, ...)");
  }
  static const std::set<std::string> kImageExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                         ".tiff", ".ppm", ".pgm",  ".pnm", ".webp"};
  std::map<Face, std::string> files;
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(folder, ec)) entries.push_back(e.path().string());
  if (ec) throw InputError(folder, 0, "", "cannot list the folder: " + ec.message());
  std::sort(entries.begin(), entries.end());
  for (const std::string& path : entries) {
    const fs::path p(path);
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (p.filename().string().front() == '.' || kImageExtensions.count(ext) == 0) continue;
    const auto face = face_from_name(p.stem().string());
    if (!face) {
      throw InputError(
          path, 0, "",
          "unknown face name '" + p.stem().string() + "' (faces are front, right, left, back, top, bottom)");
    }
    if (files.count(*face)) {
      throw InputError(
          path, 0, "",
          std::string("a second file for face ") + face_name(*face) + " (first: " + files[*face] + ")");
    }
    files[*face] = path;
  }
  if (files.empty()) {
    throw InputError(folder, 0, "",
                     "no face images (expected front.png, right.png, left.png, back.png, top.png "
                     "or bottom.png)");
  }
  std::map<Face, cv::Mat> images;
  int n = -1, depth = CV_8U, channels = 3;
  std::string first;
  for (const auto& [face, path] : files) {
    const cv::Mat m = read_image(path);
    if (m.rows != m.cols) {
      throw InputError(path, 0, "",
                       "face is " + std::to_string(m.cols) + " x " + std::to_string(m.rows) +
                           ": cube faces are square 90-degree images");
    }
    if (m.rows > kMaxFacePx) {
      throw InputError(path, 0, "",
                       "face is " + std::to_string(m.cols) + " px wide, more than the " +
                           std::to_string(kMaxFacePx) + " supported");
    }
    if ((m.depth() != CV_8U && m.depth() != CV_16U) ||
        (m.channels() != 1 && m.channels() != 3 && m.channels() != 4)) {
      throw InputError(path, 0, "",
                       "image is " + describe_type(m) + "; faces must be 8- or 16-bit grey, RGB or RGBA");
    }
    if (n < 0) {
      n = m.rows;
      first = path;
    } else if (m.rows != n) {
      throw InputError(path, 0, "",
                       "face is " + std::to_string(m.rows) + " px but " + first + " is " + std::to_string(n) +
                           " px: all faces must have the same size");
    }
    if (m.depth() == CV_16U) depth = CV_16U;
    if (m.channels() == 4) channels = 4;
    images[face] = m;
  }
  CubeFaces faces(n, CV_MAKETYPE(depth, channels));
  for (const auto& [face, m] : images) faces.set(face, m);
  return faces;
}

void save_cube_faces(const CubeFaces& faces, const std::string& folder) {
  OutputSet outputs;  // all faces or none: a half-written set would stitch with holes
  for (Face f : kAllFaces) {
    if (!faces.has(f)) continue;
    write_image(outputs.add((std::filesystem::path(folder) / (std::string(face_name(f)) + ".png")).string()),
                faces.face(f));
  }
  outputs.commit();
}

}  // namespace dome
