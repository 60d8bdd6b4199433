#pragma once
// A control signal (L, R) in percent of top wheel speed (SPEC §10):
// (100, 100) full forward, (-50, -50) full reverse, (-20, 20) and (20, -20)
// the pivot extremes. The controllers speak this; the simulation's
// ControlSignal carries the same numbers.

namespace dome::sim::control {

struct Signal {
  double left = 0;
  double right = 0;
  double mean() const { return 0.5 * (left + right); }  // M of section 5.2.1
  friend bool operator==(const Signal& a, const Signal& b) { return a.left == b.left && a.right == b.right; }
  friend bool operator!=(const Signal& a, const Signal& b) { return !(a == b); }
};

}  // namespace dome::sim::control
