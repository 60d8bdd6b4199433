#pragma once
// The five-command controller of thesis section 5.2.1 (SPEC §10): a
// three-state Mealy machine whose outputs act on the current control signal,
// with the two constraint layers of eqs. 5.1-5.2.
//
//   FORWARD  any state  (L,R) -> (M+25, M+25), to q0
//   REVERSE  any state  (L,R) -> (M-25, M-25), to q0
//   STOP     any state  (L,R) -> (0, 0),       to q0
//   LEFT     q0, q1     (L,R) -> (L-10, R+10); q2: (M-10, M+10); to q1
//   RIGHT    q0, q2     (L,R) -> (L+10, R-10); q1: (M+10, M-10); to q2
//
// Layer 1 ignores a command whose result would break |L-R| <= 40 (eq. 5.1a)
// or M in [-50, 100]. Layer 2 shifts only the output into [-50, 100]
// (eq. 5.2 and its mirror for eq. 5.1b); the machine keeps its own signal.
// From standstill it reaches 35 signals and seven forward turn radii
// (thesis Fig. 5.1). The state is public so the front end can show it.

#include <string>

#include "sim2d/control/command.h"
#include "sim2d/control/signal.h"

namespace dome::sim::control {

enum class FsmState { kStraight = 0, kTurningLeft = 1, kTurningRight = 2 };  // q0, q1, q2

// "q0", "q1", "q2".
const char* state_name(FsmState s);

struct FsmLimits {
  double step_speed = 25;   // FORWARD/REVERSE change of M (section 5.2.1)
  double step_turn = 10;    // LEFT/RIGHT change of each wheel
  double max_difference = 40;  // eq. 5.1a
  double min_signal = -50;     // eq. 5.1b
  double max_signal = 100;     // eq. 5.1b
};

class DiscreteController {
 public:
  explicit DiscreteController(const FsmLimits& limits = {}) : limits_(limits) {}

  // Applies one command; returns false when layer 1 ignored it.
  bool apply(Command c);
  // What apply(c) would lead to, without changing anything: the machine's
  // (internal) signal and state; `accepted` false when layer 1 blocks it.
  struct Transition {
    bool accepted = false;
    FsmState state = FsmState::kStraight;
    Signal internal;
  };
  Transition preview(Command c) const;

  // Back to q0 at standstill.
  void reset();

  FsmState state() const { return state_; }
  // The machine's own, unshifted signal.
  const Signal& internal() const { return internal_; }
  // The signal sent to the chair: layer 2 applied to internal().
  Signal output() const { return layer2(internal_); }
  const FsmLimits& limits() const { return limits_; }

  // Layer 2 on any signal.
  Signal layer2(const Signal& s) const;

 private:
  FsmLimits limits_;
  FsmState state_ = FsmState::kStraight;
  Signal internal_;
};

}  // namespace dome::sim::control
