#include "sim2d/control/joystick.h"

#include <algorithm>
#include <cmath>

#include "projection/core/checks.h"
#include "projection/core/error.h"

namespace dome::sim::control {

void JoystickOptions::validate() const {
  require_in(speed_scale, 0, 1, "speed_scale");
  require_in(max_forward, 0, 100, "max_forward");
  require_in(max_reverse, 0, 100, "max_reverse");
  require_in(max_turn, 0, 100, "max_turn");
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
