// Script parsing and playback (SPEC §11 `dome sim --script`).
#include <gtest/gtest.h>

#include "projection/core/error.h"
#include "sim2d/control/script.h"
#include "tests/input_error_check.h"

namespace dome::sim::control {
namespace {

std::string error_of(const std::string& text) {
  return test::error_of([&] { Script::parse(text, "s.csv"); });
}

TEST(Script, SignalScriptHoldsEachRow) {
  ScriptedController c(Script::parse("t,left,right\n0,10,10\n# comment\n\n1.5,60,40\r\n3,0,0\n", "s.csv"));
  EXPECT_EQ(c.script().kind, Script::Kind::kSignal);
  EXPECT_EQ(c.script().rows.size(), 3u);
  EXPECT_DOUBLE_EQ(c.update(0.5).left, 10);
  EXPECT_DOUBLE_EQ(c.update(1.49).right, 10);
  const Signal s = c.update(1.5);
  EXPECT_DOUBLE_EQ(s.left, 60);
  EXPECT_DOUBLE_EQ(s.right, 40);
  EXPECT_DOUBLE_EQ(c.update(10).left, 0);
  EXPECT_DOUBLE_EQ(c.script().end_time(), 3);
}

TEST(Script, CommandScriptDrivesTheMachine) {
  ScriptedController c(Script::parse("t,command\n0,F\n1,FORWARD\n2,r\n", "s.csv"));
  std::vector<Command> issued;
  EXPECT_DOUBLE_EQ(c.update(0, &issued).left, 25);
  const Signal s = c.update(2.0, &issued);
  EXPECT_DOUBLE_EQ(s.left, 60);
  EXPECT_DOUBLE_EQ(s.right, 40);
  EXPECT_EQ(issued.size(), 3u);
  EXPECT_EQ(c.fsm().state(), FsmState::kTurningRight);
}

TEST(Script, ReplaysARunLog) {
  const Script s = Script::parse(
      "t,x,y,heading,v,omega,left,right,state,event\n0,0,0,0,0,0,25,25,q0,cmd:FORWARD\n"
      "0.1,0,0,0,0,0,30,20,q2,\n",
      "run.csv");
  EXPECT_EQ(s.kind, Script::Kind::kReplay);
  ScriptedController c(s);
  EXPECT_DOUBLE_EQ(c.update(0.2).left, 30);
}

TEST(Script, BadInputNamesLineAndField) {
  EXPECT_NE(error_of("t,left,right\n0,1,1\n2,1,1\n1,1,1\n").find("s.csv:4: t: time goes backwards"),
            std::string::npos);
  EXPECT_NE(error_of("t,left,right\n0,abc,1\n").find("s.csv:2: left: expected a finite number, got 'abc'"),
            std::string::npos);
  EXPECT_NE(error_of("t,command\n0,X\n").find("s.csv:2: command: unknown command 'X'"), std::string::npos);
  EXPECT_NE(error_of("t,left\n0,1\n").find("s.csv:1: header"), std::string::npos);
  EXPECT_NE(error_of("t,left,right\n0,1\n").find("s.csv:2: expected 3 fields (t,left,right), got 2"),
            std::string::npos);
  EXPECT_NE(error_of("").find("s.csv: the script is empty"), std::string::npos);
  EXPECT_NE(error_of("t,left,right\n-1,0,0\n").find("s.csv:2: t: time must not be negative"),
            std::string::npos);
  EXPECT_NE(error_of("t,left,right\nnan,0,0\n").find("s.csv:2: t"), std::string::npos);
  EXPECT_NE(error_of("t,left,right\n0,0,150\n").find("s.csv:2: right"), std::string::npos);
  EXPECT_EQ(error_of("t,left,right\n0,0,0\n0,5,5\n"), "");  // equal times are fine
}

}  // namespace
}  // namespace dome::sim::control
