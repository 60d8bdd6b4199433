#include "projection/frame_geometry.h"

#include <cmath>
#include <string>
#include <utility>
#include <nlohmann/json.hpp>

#include "projection/core/error.h"
#include "projection/core/json.h"

namespace dome {

void FrameGeometry::validate() const {
  if (width <= 0) throw InputError("", 0, "width", "must be a positive number of pixels");
  if (height <= 0) throw InputError("", 0, "height", "must be a positive number of pixels");
  for (const auto& [side, name] : {std::pair{width, "width"}, std::pair{height, "height"}}) {
    if (side > kMaxSidePx)
      throw InputError("", 0, name, "must be at most " + std::to_string(kMaxSidePx) + " pixels, got " + std::to_string(side));
  }
  if (static_cast<long long>(width) * height > kMaxPixels) {
    throw InputError("", 0, "width",
                     std::to_string(width) + " x " + std::to_string(height) + " is more than the limit of " +
                         std::to_string(kMaxPixels) + " pixels (8192 x 8192)");
  }
  if (!std::isfinite(centre_x_px) || !std::isfinite(centre_y_px)) {
    throw InputError("", 0, "circle_centre_px", "expected finite numbers");
  }
  if (!(radius_px > 0) || !std::isfinite(radius_px))
    throw InputError("", 0, "circle_radius_px", "must be positive");
}

FrameGeometry frame_geometry_from_json(const JsonValue& j) {
  j.allow_only({"width", "height", "circle_centre_px", "circle_radius_px"});
  FrameGeometry f;
  if (j.has("width")) f.width = j["width"].integer();
  if (j.has("height")) f.height = j["height"].integer();
  if (j.has("circle_centre_px")) {
    const Eigen::Vector2d c = j["circle_centre_px"].vector2();
    f.centre_x_px = c.x();
    f.centre_y_px = c.y();
  }
  if (j.has("circle_radius_px")) f.radius_px = j["circle_radius_px"].number();
  j.check([&] { f.validate(); });
  return f;
}
nlohmann::json to_json(const FrameGeometry& f) {
  return {{"width", f.width},
          {"height", f.height},
          {"circle_centre_px", {f.centre_x_px, f.centre_y_px}},
          {"circle_radius_px", f.radius_px}};
}

}  // namespace dome
