#pragma once
// What a dome frame shows at each output pixel: the direction, in the dome
// frame and seen from the viewer's eye, of the scene point drawn there. The
// stitcher builds its lookup table from any ViewMap, so a new way of building
// frames (SPIClops mode, the exact calibrated warp, a warp mesh read from a
// file) is a new ViewMap and no change to the stitcher.
//
// To add one: derive from ViewMap and implement view_from_pixel; override
// view_row if a whole row can be computed faster than pixel by pixel.

#include <Eigen/Core>
#include <optional>

#include "projection/frame_geometry.h"
#include "projection/sweet_spot.h"

namespace dome {

class ViewMap {
 public:
  virtual ~ViewMap() = default;
  virtual const FrameGeometry& frame() const = 0;
  // View direction (dome frame, any length > 0) for an output pixel, or
  // nothing where the frame must show the background.
  virtual std::optional<Eigen::Vector3d> view_from_pixel(const Eigen::Vector2d& pixel) const = 0;
};

// SPIClops mode (SPEC §7a): the inverse sweet-spot map for settings s. Pixels
// outside the frame or the image circle show the background.
class SweetSpotViewMap final : public ViewMap {
 public:
  SweetSpotViewMap(const FrameGeometry& frame, const SweetSpotSettings& settings) : map_(frame, settings) {}
  const FrameGeometry& frame() const override { return map_.frame(); }
  std::optional<Eigen::Vector3d> view_from_pixel(const Eigen::Vector2d& pixel) const override {
    if (!map_.frame().drawable(pixel)) return std::nullopt;
    return map_.view_from_frame(pixel);
  }
  const SweetSpotMap& map() const { return map_; }

 private:
  SweetSpotMap map_;
};

}  // namespace dome
