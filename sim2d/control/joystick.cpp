#include "sim2d/control/joystick.h"

#include <cmath>

#include "projection/core/error.h"

#include <algorithm>

namespace dome::sim::control {

void JoystickOptions::validate() const {
  auto fail = [](const char* field, const std::string& message) { throw InputError("", 0, field, message); };
  if (!(speed_scale >= 0 && speed_scale <= 1)) fail("speed_scale", "must be in [0, 1]");
  for (const auto& [field, v] : {std::pair<const char*, double>{"max_forward", max_forward}, {"max_reverse", max_reverse},
                                 {"max_turn", max_turn}}) {
    if (!(v >= 0 && v <= 100)) fail(field, "must be in [0, 100] percent of top speed");
  }
}

Signal joystick_signal(double x_norm, double y_norm, const JoystickOptions& o) {
  const double xn = std::clamp(x_norm, -1.0, 1.0);
  const double yn = std::clamp(y_norm, -1.0, 1.0);
  const double y = yn >= 0 ? yn * o.max_forward : yn * o.max_reverse;
  const double x = xn * o.max_turn;
  const double s = std::clamp(o.speed_scale, 0.0, 1.0);
  return {s * (y + x), s * (y - x)};
}

}  // namespace dome::sim::control
