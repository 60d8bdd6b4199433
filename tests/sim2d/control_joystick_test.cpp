// Joystick mapping and the command names (SPEC §10).
#include <gtest/gtest.h>

#include "sim2d/control/command.h"
#include "sim2d/control/joystick.h"

namespace dome::sim::control {
namespace {

TEST(Joystick, ExtremesMatchTheSpec) {
  const Signal fwd = joystick_signal(0, 1);
  EXPECT_DOUBLE_EQ(fwd.left, 100);
  EXPECT_DOUBLE_EQ(fwd.right, 100);
  const Signal rev = joystick_signal(0, -1);
  EXPECT_DOUBLE_EQ(rev.left, -50);
  EXPECT_DOUBLE_EQ(rev.right, -50);
  const Signal pivot_left = joystick_signal(-1, 0);
  EXPECT_DOUBLE_EQ(pivot_left.left, -20);
  EXPECT_DOUBLE_EQ(pivot_left.right, 20);
  const Signal pivot_right = joystick_signal(1, 0);
  EXPECT_DOUBLE_EQ(pivot_right.left, 20);
  EXPECT_DOUBLE_EQ(pivot_right.right, -20);
}

TEST(Joystick, IsYPlusXYMinusXAndClamps) {
  const Signal s = joystick_signal(0.5, 0.5);  // x = 10, y = 50
  EXPECT_DOUBLE_EQ(s.left, 60);
  EXPECT_DOUBLE_EQ(s.right, 40);
  const Signal c = joystick_signal(3, 7);
  EXPECT_DOUBLE_EQ(c.left, 120);
  EXPECT_DOUBLE_EQ(c.right, 80);
}

TEST(Joystick, SpeedScaleLowersAllOfIt) {
  JoystickOptions o;
  o.speed_scale = 0.25;
  const Signal s = joystick_signal(0.5, 0.5, o);
  EXPECT_DOUBLE_EQ(s.left, 15);
  EXPECT_DOUBLE_EQ(s.right, 10);
}

TEST(Command, NamesAndLettersRoundTrip) {
  for (Command c : kAllCommands) {
    EXPECT_EQ(parse_command(command_name(c)), c);
    EXPECT_EQ(parse_command(std::string(1, command_letter(c))), c);
  }
  EXPECT_EQ(parse_command("forward"), Command::kForward);
  EXPECT_EQ(parse_command("b"), Command::kReverse);
  EXPECT_FALSE(parse_command("X"));
  EXPECT_FALSE(parse_command(""));
  EXPECT_FALSE(parse_command("FORWARDS"));
}

}  // namespace
}  // namespace dome::sim::control
