// The five-command controller against SPEC §10 and thesis section 5.2.1.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <queue>
#include <set>

#include "sim2d/control/discrete_controller.h"

namespace dome::sim::control {
namespace {

DiscreteController after(std::initializer_list<Command> commands) {
  DiscreteController c;
  for (Command cmd : commands) c.apply(cmd);
  return c;
}

void expect_signal(const Signal& s, double l, double r) {
  EXPECT_DOUBLE_EQ(s.left, l);
  EXPECT_DOUBLE_EQ(s.right, r);
}

// Breadth-first search over (state, internal signal) from standstill.
std::set<std::pair<double, double>> reachable_internal() {
  std::set<std::tuple<int, double, double>> seen;
  std::set<std::pair<double, double>> signals;
  std::queue<DiscreteController> todo;
  todo.push(DiscreteController{});
  while (!todo.empty()) {
    const DiscreteController c = todo.front();
    todo.pop();
    if (!seen.insert({static_cast<int>(c.state()), c.internal().left, c.internal().right}).second) continue;
    signals.insert({c.internal().left, c.internal().right});
    for (Command cmd : kAllCommands) {
      DiscreteController n = c;
      if (n.apply(cmd)) todo.push(n);
    }
  }
  return signals;
}

TEST(DiscreteController, ThirtyFiveSignalsReachableFromStandstill) {
  const auto signals = reachable_internal();
  EXPECT_EQ(signals.size(), 35u);  // thesis Fig. 5.1a
  // Independently: 7 means (-50..100 step 25) x 5 differences (-40..40 step 20).
  std::set<std::pair<double, double>> grid;
  for (int m = -50; m <= 100; m += 25) {
    for (int d = -40; d <= 40; d += 20) grid.insert({m + d / 2.0, m - d / 2.0});
  }
  EXPECT_EQ(signals, grid);
}

TEST(DiscreteController, ForwardForwardRightGivesSixtyForty) {
  const DiscreteController c = after({Command::kForward, Command::kForward, Command::kRight});
  expect_signal(c.output(), 60, 40);  // thesis Fig. 5.1a, the cross
  EXPECT_EQ(c.state(), FsmState::kTurningRight);
}

TEST(DiscreteController, SevenForwardTurnRadiiBesidesPivots) {
  // Turn radius of a differential drive with track b: b/2 (L+R)/(L-R);
  // here in units of the track, taken from the outputs (after layer 2).
  std::set<long> radii;
  for (const auto& [l, r] : reachable_internal()) {
    DiscreteController probe;
    const Signal out = probe.layer2({l, r});
    const double mean = out.mean();
    if (mean <= 0 || out.left == out.right) continue;  // not forward, or straight
    radii.insert(std::lround(1e6 * 0.5 * std::abs((out.left + out.right) / (out.left - out.right))));
  }
  EXPECT_EQ(radii.size(), 7u);  // thesis Fig. 5.1b
}

TEST(DiscreteController, ForwardAndReverseKeepTheMeanStepAndStraighten) {
  DiscreteController c = after({Command::kForward, Command::kLeft});  // (15, 35) q1
  expect_signal(c.internal(), 15, 35);
  EXPECT_TRUE(c.apply(Command::kForward));
  expect_signal(c.internal(), 50, 50);
  EXPECT_EQ(c.state(), FsmState::kStraight);
  EXPECT_TRUE(c.apply(Command::kRight));
  EXPECT_TRUE(c.apply(Command::kReverse));  // from q2 too
  expect_signal(c.internal(), 25, 25);
  EXPECT_EQ(c.state(), FsmState::kStraight);
  EXPECT_TRUE(c.apply(Command::kReverse));
  EXPECT_TRUE(c.apply(Command::kReverse));
  expect_signal(c.internal(), -25, -25);
}

TEST(DiscreteController, StopAlwaysGoesToStandstillInQ0) {
  for (auto seq : {std::vector<Command>{Command::kForward, Command::kLeft},
                   std::vector<Command>{Command::kReverse, Command::kRight, Command::kRight},
                   std::vector<Command>{}}) {
    DiscreteController c;
    for (Command x : seq) c.apply(x);
    EXPECT_TRUE(c.apply(Command::kStop));
    expect_signal(c.internal(), 0, 0);
    EXPECT_EQ(c.state(), FsmState::kStraight);
  }
}

TEST(DiscreteController, LeftInQ0AndQ1SlowsLeftSpeedsRight) {
  DiscreteController c = after({Command::kForward, Command::kForward});
  EXPECT_TRUE(c.apply(Command::kLeft));  // q0
  expect_signal(c.internal(), 40, 60);
  EXPECT_EQ(c.state(), FsmState::kTurningLeft);
  EXPECT_TRUE(c.apply(Command::kLeft));  // q1: tighter
  expect_signal(c.internal(), 30, 70);
  EXPECT_EQ(c.state(), FsmState::kTurningLeft);
}

TEST(DiscreteController, LeftInQ2TurnsLeftAtOnceFromTheMean) {
  DiscreteController c = after({Command::kForward, Command::kForward, Command::kRight, Command::kRight});
  expect_signal(c.internal(), 70, 30);
  EXPECT_TRUE(c.apply(Command::kLeft));
  expect_signal(c.internal(), 40, 60);  // (M-10, M+10), not straight ahead
  EXPECT_EQ(c.state(), FsmState::kTurningLeft);
}

TEST(DiscreteController, RightMirrorsLeft) {
  DiscreteController c = after({Command::kForward});
  EXPECT_TRUE(c.apply(Command::kRight));  // q0
  expect_signal(c.internal(), 35, 15);
  EXPECT_TRUE(c.apply(Command::kRight));  // q2
  expect_signal(c.internal(), 45, 5);
  EXPECT_TRUE(c.apply(Command::kLeft));  // q2: (M-10, M+10)
  expect_signal(c.internal(), 15, 35);
  EXPECT_TRUE(c.apply(Command::kLeft));  // q1
  expect_signal(c.internal(), 5, 45);
  EXPECT_TRUE(c.apply(Command::kRight));  // q1: (M+10, M-10)
  expect_signal(c.internal(), 35, 15);
  EXPECT_EQ(c.state(), FsmState::kTurningRight);
}

TEST(DiscreteController, PivotFromStandstill) {
  DiscreteController c = after({Command::kLeft, Command::kLeft});
  expect_signal(c.output(), -20, 20);  // pivot extreme (SPEC §10)
}

TEST(DiscreteController, Layer1BlocksDifferenceBeyondForty) {
  DiscreteController c = after({Command::kForward, Command::kLeft, Command::kLeft});  // (5, 45)
  expect_signal(c.internal(), 5, 45);
  EXPECT_FALSE(c.apply(Command::kLeft));  // would be (-5, 55): |L-R| = 60
  expect_signal(c.internal(), 5, 45);
  EXPECT_EQ(c.state(), FsmState::kTurningLeft);
  DiscreteController r = after({Command::kRight, Command::kRight});
  EXPECT_FALSE(r.apply(Command::kRight));
  expect_signal(r.internal(), 20, -20);
  EXPECT_EQ(r.state(), FsmState::kTurningRight);
}

TEST(DiscreteController, Layer1BlocksMeanOutsideRangeAndKeepsState) {
  DiscreteController c = after({Command::kForward, Command::kForward, Command::kForward, Command::kForward});
  expect_signal(c.internal(), 100, 100);
  c.apply(Command::kLeft);  // (90, 110), q1
  EXPECT_FALSE(c.apply(Command::kForward));  // M would be 125
  expect_signal(c.internal(), 90, 110);
  EXPECT_EQ(c.state(), FsmState::kTurningLeft);  // unchanged, not q0
  DiscreteController b = after({Command::kReverse, Command::kReverse});
  expect_signal(b.internal(), -50, -50);
  EXPECT_FALSE(b.apply(Command::kReverse));  // M would be -75
  expect_signal(b.internal(), -50, -50);
  EXPECT_FALSE(b.preview(Command::kReverse).accepted);
}

TEST(DiscreteController, Layer2ShiftsOutputDownButMachineKeepsItsSignal) {
  DiscreteController c = after({Command::kForward, Command::kForward, Command::kForward, Command::kForward,
                                Command::kRight});
  expect_signal(c.internal(), 110, 90);
  expect_signal(c.output(), 100, 80);  // the thesis's example of eq. 5.2
  c.apply(Command::kRight);
  expect_signal(c.internal(), 120, 80);
  expect_signal(c.output(), 100, 60);
  c.apply(Command::kLeft);  // acts on the machine's (120, 80), not on (100, 60)
  expect_signal(c.internal(), 90, 110);
  expect_signal(c.output(), 80, 100);
}

TEST(DiscreteController, Layer2ShiftsOutputUpBelowMinusFifty) {
  DiscreteController c = after({Command::kReverse, Command::kReverse, Command::kLeft, Command::kLeft});
  expect_signal(c.internal(), -70, -30);
  expect_signal(c.output(), -50, -10);  // keeps eq. 5.1b
  EXPECT_EQ(c.output().left - c.output().right, c.internal().left - c.internal().right);
}

TEST(DiscreteController, PreviewDoesNotChangeAnything) {
  DiscreteController c = after({Command::kForward});
  const auto p = c.preview(Command::kLeft);
  EXPECT_TRUE(p.accepted);
  expect_signal(p.internal, 15, 35);
  EXPECT_EQ(p.state, FsmState::kTurningLeft);
  expect_signal(c.internal(), 25, 25);
  EXPECT_EQ(c.state(), FsmState::kStraight);
}

}  // namespace
}  // namespace dome::sim::control
