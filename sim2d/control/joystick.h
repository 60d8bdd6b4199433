#pragma once
// Joystick to control signal (SPEC §10, thesis section 5.2.1): deflection
// (x, y), x right, y forward, maps to (y + x, y - x) with y in [-50, 100]
// and x in [-20, 20]; a speed scale in [0, 1] lowers all of it (a
// brain-computer interface needs a slow chair).

#include "sim2d/control/signal.h"

namespace dome::sim::control {

struct JoystickOptions {
  double speed_scale = 1.0;  // multiplies the whole signal; 1 = full speed
  double max_forward = 100;  // y range, percent
  double max_reverse = 50;
  double max_turn = 20;  // x range, percent

  // Throws InputError naming the field: speed scale in [0, 1], ranges in [0, 100] %.
  void validate() const;
};

// x_norm, y_norm in [-1, 1] (stick deflection; out-of-range values are
// clamped). y_norm = 1 is full forward, -1 full reverse; x_norm = 1 full right.
Signal joystick_signal(double x_norm, double y_norm, const JoystickOptions& options = {});

}  // namespace dome::sim::control
