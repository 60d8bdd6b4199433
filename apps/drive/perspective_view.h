#pragma once
// The standard perspective view for an ordinary monitor (the thesis's home
// use, section 2.4): a pinhole camera looking forward (-z) with square
// pixels and a given horizontal field of view. A ViewMap, so the same
// stitcher turns cube faces into it.

#include <cmath>

#include "projection/view_map.h"

namespace dome::drive {

class PerspectiveViewMap final : public ViewMap {
 public:
  PerspectiveViewMap(int width, int height, double hfov_deg) {
    frame_.width = width;
    frame_.height = height;
    frame_.centre_x_px = width / 2.0;
    frame_.centre_y_px = height / 2.0;
    frame_.radius_px = width / 2.0;
    tan_half_ = std::tan(hfov_deg * M_PI / 360.0);
  }
  const FrameGeometry& frame() const override { return frame_; }
  std::optional<Eigen::Vector3d> view_from_pixel(const Eigen::Vector2d& p) const override {
    const double x = (2.0 * p.x() / frame_.width - 1.0) * tan_half_;
    const double y = (1.0 - 2.0 * p.y() / frame_.height) * tan_half_ * frame_.height / frame_.width;
    return Eigen::Vector3d(x, y, -1.0);
  }

 private:
  FrameGeometry frame_;
  double tan_half_;
};

}  // namespace dome::drive
