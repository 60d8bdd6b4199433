#pragma once
// The projected frame and its image circle (SPEC §2 "Frame pixels").
//
// Continuous pixel coordinates: origin at the top-left corner of the top-left
// pixel, x right, y down; the centre of pixel (i, j) is (i + 0.5, j + 0.5).
// Normalised coordinates: u = (x - cx) / r, v = (cy - y) / r (v up), so the
// image circle is u^2 + v^2 <= 1.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace dome {

class JsonValue;

struct FrameGeometry {
  // The largest frame: 16384 px a side and 2^26 pixels (an 8K fulldome
  // master, 8192 x 8192). A frame's warp table and images take tens of bytes
  // a pixel, so this keeps one run within a few gigabytes.
  static constexpr int kMaxSidePx = 16384;
  static constexpr long long kMaxPixels = 8192LL * 8192LL;

  int width = 1024;            // frame width in pixels
  int height = 768;            // frame height in pixels
  double centre_x_px = 512.0;  // image-circle centre, x
  double centre_y_px =
      512.0;  // image-circle centre, y (from the top; thesis Fig. 4.1 gives 256 from the bottom)
  double radius_px = 512.0;  // image-circle radius: 90 degrees off axis under the ideal lens

  // The default layout scaled to another frame: the image circle spans the
  // width and touches the top edge (centre and radius width / 2), as the
  // thesis's 1024 x 768 frame does. Used for test and benchmark sizes.
  static FrameGeometry circle_spanning_width(int width, int height) {
    FrameGeometry f;
    f.width = width;
    f.height = height;
    f.centre_x_px = f.centre_y_px = f.radius_px = width / 2.0;
    return f;
  }

  // Throws InputError naming the field (as in JSON: "width",
  // "circle_radius_px") unless sizes are positive and within the limits
  // above and the circle's centre and radius are finite (radius positive).
  void validate() const;

  Eigen::Vector2d normalised_from_pixel(const Eigen::Vector2d& pixel) const {
    return {(pixel.x() - centre_x_px) / radius_px, (centre_y_px - pixel.y()) / radius_px};
  }
  Eigen::Vector2d pixel_from_normalised(const Eigen::Vector2d& uv) const {
    return {centre_x_px + uv.x() * radius_px, centre_y_px - uv.y() * radius_px};
  }
  bool in_frame(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() <= width && pixel.y() <= height;
  }
  bool in_circle(const Eigen::Vector2d& pixel) const {
    return normalised_from_pixel(pixel).squaredNorm() <= 1.0;
  }
  // In the frame and in the image circle: a pixel the projector can show.
  bool drawable(const Eigen::Vector2d& pixel) const { return in_frame(pixel) && in_circle(pixel); }

  bool operator==(const FrameGeometry& o) const {
    return width == o.width && height == o.height && centre_x_px == o.centre_x_px &&
           centre_y_px == o.centre_y_px && radius_px == o.radius_px;
  }
  bool operator!=(const FrameGeometry& o) const { return !(*this == o); }
};

// JSON: {"width": 1024, "height": 768, "circle_centre_px": [512, 512],
// "circle_radius_px": 512}; missing keys keep their defaults.
FrameGeometry frame_geometry_from_json(const JsonValue& j);
nlohmann::json to_json(const FrameGeometry& frame);

}  // namespace dome
