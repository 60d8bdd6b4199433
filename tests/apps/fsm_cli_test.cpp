// End-to-end tests of `dome fsm` (SPEC §11).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(FsmCli, StepsOfTheThesisExample) {
  const auto j = json_of(run_dome({"fsm", "--commands", "F,F,R,L,B,S", "--json"}));
  const auto& steps = j["steps"];
  ASSERT_EQ(steps.size(), 6u);
  // Worked by hand from SPEC §10: F (25,25) q0; F (50,50) q0; R (60,40) q2;
  // L from q2 (M-10, M+10) = (40,60) q1; B (M-25) = (25,25) q0; S (0,0) q0.
  const char* states[] = {"q0", "q0", "q2", "q1", "q0", "q0"};
  const double internal[][2] = {{25, 25}, {50, 50}, {60, 40}, {40, 60}, {25, 25}, {0, 0}};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(steps[i]["state"], states[i]) << i;
    EXPECT_EQ(steps[i]["internal"][0].get<double>(), internal[i][0]) << i;
    EXPECT_EQ(steps[i]["internal"][1].get<double>(), internal[i][1]) << i;
    EXPECT_EQ(steps[i]["output"], steps[i]["internal"]) << i;
    EXPECT_TRUE(steps[i]["accepted"].get<bool>());
  }
}

TEST(FsmCli, ShowsLayerOneAndLayerTwo) {
  const RunResult r = run_dome({"fsm", "--commands=F,F,F,F,F,R,R", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = nlohmann::json::parse(r.out)["steps"];
  EXPECT_FALSE(steps[4]["accepted"].get<bool>());  // M would be 125
  EXPECT_EQ(steps[5]["internal"], nlohmann::json({110, 90}));
  EXPECT_EQ(steps[5]["output"], nlohmann::json({100, 80}));  // eq. 5.2
  EXPECT_EQ(steps[6]["output"], nlohmann::json({100, 60}));
}

TEST(FsmCli, PlainOutputHasOneLinePerStep) {
  const RunResult r = run_dome({"fsm", "--commands", "F,R"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 3);
  EXPECT_NE(r.out.find("2 R yes q2 35.0,15.0 35.0,15.0"), std::string::npos) << r.out;
}

TEST(FsmCli, UnknownLetterExitsTwoWithOneLine) {
  for (const char* bad : {"F,X,R", "F,,R", "F,R,", "FORWARDS"}) {
    const RunResult r = run_dome({"fsm", "--commands", bad, "--json"});
    expect_bad_input(r, "--commands");
    EXPECT_TRUE(r.out.empty());
  }
  const RunResult x = run_dome({"fsm", "--commands", "F,X,R"});
  EXPECT_NE(x.err.find("unknown command 'X' at position 2"), std::string::npos) << x.err;
}

TEST(FsmCli, MissingCommandsIsBadInput) {
  const RunResult r = run_dome({"fsm"});
  expect_bad_input(r);
}

}  // namespace
}  // namespace dome::test
