#include "projection/frame_geometry.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "projection/error.h"
#include "projection/json_fields.h"

namespace dome {

void FrameGeometry::validate(const std::string& file) const {
  if (width <= 0) throw InputError(file, 0, "frame.width", "must be a positive number of pixels");
  if (height <= 0) throw InputError(file, 0, "frame.height", "must be a positive number of pixels");
  if (!std::isfinite(centre_x_px) || !std::isfinite(centre_y_px)) {
    throw InputError(file, 0, "frame.circle_centre_px", "need finite numbers");
  }
  if (!(radius_px > 0) || !std::isfinite(radius_px)) {
    throw InputError(file, 0, "frame.circle_radius_px", "must be positive");
  }
}

FrameGeometry frame_geometry_from_json(const nlohmann::json& j, const std::string& file,
                                       const std::string& field) {
  if (!j.is_object()) throw InputError(file, 0, field, "need a JSON object");
  FrameGeometry f;
  if (j.contains("width")) f.width = json_int(j, "width", file, field);
  if (j.contains("height")) f.height = json_int(j, "height", file, field);
  if (j.contains("circle_centre_px")) {
    const Eigen::Vector2d c = json_vector2(j, "circle_centre_px", file, field);
    f.centre_x_px = c.x();
    f.centre_y_px = c.y();
  }
  if (j.contains("circle_radius_px")) f.radius_px = json_number(j, "circle_radius_px", file, field);
  f.validate(file);
  return f;
}

nlohmann::json to_json(const FrameGeometry& f) {
  return {{"width", f.width},
          {"height", f.height},
          {"circle_centre_px", {f.centre_x_px, f.centre_y_px}},
          {"circle_radius_px", f.radius_px}};
}

}  // namespace dome
