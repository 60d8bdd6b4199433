#include "sim2d/control/discrete_controller.h"

#include <algorithm>
#include <cmath>

#include "projection/core/names.h"

namespace dome::sim::control {

const char* state_name(FsmState s) {
  static constexpr EnumNames<FsmState, 3> kStates = {
      {{FsmState::kStraight, "q0"}, {FsmState::kTurningLeft, "q1"}, {FsmState::kTurningRight, "q2"}}};
  return name_of(kStates, s);
}

DiscreteController::Transition DiscreteController::preview(Command c) const {
  const double l = internal_.left, r = internal_.right, m = internal_.mean();
  const double t = limits_.step_turn;
  Transition next;
  switch (c) {
    case Command::kForward:
      next = {true, FsmState::kStraight, {m + limits_.step_speed, m + limits_.step_speed}};
      break;
    case Command::kReverse:
      next = {true, FsmState::kStraight, {m - limits_.step_speed, m - limits_.step_speed}};
      break;
    case Command::kStop:
      next = {true, FsmState::kStraight, {0, 0}};
      break;
    case Command::kLeft:
      next.state = FsmState::kTurningLeft;
      next.internal = state_ == FsmState::kTurningRight ? Signal{m - t, m + t} : Signal{l - t, r + t};
      break;
    case Command::kRight:
      next.state = FsmState::kTurningRight;
      next.internal = state_ == FsmState::kTurningLeft ? Signal{m + t, m - t} : Signal{l + t, r - t};
      break;
  }
  // Layer 1 (eq. 5.1a and M in [-50, 100]); a small tolerance for the
  // half-sums of the mean.
  const double eps = 1e-9;
  const double mean = next.internal.mean();
  next.accepted = std::abs(next.internal.left - next.internal.right) <= limits_.max_difference + eps &&
                  mean >= limits_.min_signal - eps && mean <= limits_.max_signal + eps;
  return next;
}

bool DiscreteController::apply(Command c) {
  const Transition next = preview(c);
  if (!next.accepted) return false;
  state_ = next.state;
  internal_ = next.internal;
  return true;
}

void DiscreteController::reset() {
  state_ = FsmState::kStraight;
  internal_ = {};
}

Signal DiscreteController::layer2(const Signal& s) const {
  Signal out = s;
  const double hi = std::max(out.left, out.right);
  if (hi > limits_.max_signal) {  // eq. 5.2
    const double c = hi - limits_.max_signal;
    out.left -= c;
    out.right -= c;
  }
  const double lo = std::min(out.left, out.right);
  if (lo < limits_.min_signal) {  // the mirror image, which keeps eq. 5.1b
    const double c = limits_.min_signal - lo;
    out.left += c;
    out.right += c;
  }
  return out;
}

}  // namespace dome::sim::control
