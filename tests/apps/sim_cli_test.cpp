// End-to-end tests of `dome sim` with the physics of issue 7: worlds, logs,
// touches, and bad input (the script and TCP handling are tested by control's
// own tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "projection/core/text.h"
#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(SimCli, DrivingIntoTheHallWallLogsOneTouchAndMetricsCountIt) {
  TempDir dir;
  const auto j = json_of(run_hall_script(dir, "t,left,right\n0,100,100\n", "8"));
  EXPECT_EQ(j["collisions"], 1);
  const std::string log = read_text_file(dir.file("run.csv"));
  EXPECT_EQ(log.rfind("t,x,y,heading,v,omega,left,right,state,event", 0), 0u);
  EXPECT_NE(log.find("touch:north wall"), std::string::npos);
  const RunResult m = run_dome({"metrics", "--log", dir.file("run.csv"), "--world", "hall", "--json"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(nlohmann::json::parse(m.out)["collisions"], 1);
  // Same input, same log, bit for bit.
  ASSERT_EQ(run_hall_script(dir, "t,left,right\n0,100,100\n", "8", "run2.csv").exit_code, 0);
  EXPECT_EQ(read_text_file(dir.file("run2.csv")), log);
}

const char* kScript = "t,left,right\n0,50,50\n";

BadInput sim_case(const char* name, const char* world, const char* script, const char* expect) {
  BadInput c{name,
             {"sim", "--world", world ? "{dir}/w.json" : "hall", "--script", "{dir}/s.csv", "--duration", "2",
              "--log", "{dir}/run.csv"},
             {{"s.csv", script}},
             expect};
  if (world) c.files.emplace_back("w.json", world);
  return c;
}

class SimBadInput : public BadInputTest {};
TEST_P(SimBadInput, ExitsTwoWithOneLineAndNoLog) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, SimBadInput,
    ::testing::Values(
        sim_case("world_missing_field",
                 "{\n  \"name\": \"w\",\n  \"bounds\": [0, 0, 5, 5],\n  \"walls\": []\n}\n", kScript,
                 "w.json:1: starts: missing field"),
        sim_case(
            "self_intersecting_wall",
            "{\n  \"name\": \"w\",\n  \"bounds\": [0, 0, 5, 5],\n  \"walls\": [\n    {\"name\": \"zig\",\n"
            "     \"points\": [[0, 0], [4, 4], [4, 0], [0, 4]]}\n  ],\n"
            "  \"starts\": [{\"name\": \"a\", \"pose\": [1, 2, 0]}]\n}\n",
            kScript, "w.json:6: walls[0].points: the wall 'zig' crosses itself"),
        sim_case("start_outside",
                 "{\n  \"name\": \"w\",\n  \"bounds\": [0, 0, 5, 5],\n  \"walls\": [],\n"
                 "  \"starts\": [\n    {\"name\": \"a\",\n     \"pose\": [7, 2, 0]}\n  ]\n}\n",
                 kScript, "w.json:7: starts[0].pose: the start 'a' is outside the world's bounds"),
        sim_case("script_time_backwards", nullptr, "t,left,right\n0,50,50\n2,50,50\n1,20,20\n", "s.csv:4"),
        sim_case("script_text", nullptr, "t,left,right\n0,50,abc\n", "s.csv:2"),
        // Once an endless loop: the duration is capped at 1e8 steps, given or from the script.
        BadInput{"endless_duration",
                 {"sim", "--world", "hall", "--script", "{dir}/s.csv", "--duration", "1e12", "--log",
                  "{dir}/run.csv"},
                 {{"s.csv", kScript}},
                 "--duration: 1e+12 s is more than 1e8 steps"},
        BadInput{"endless_script",
                 {"sim", "--world", "hall", "--script", "{dir}/s.csv", "--log", "{dir}/run.csv"},
                 {{"s.csv", "t,left,right\n0,50,50\n1e300,0,0\n"}},
                 "--duration: 1e+300 s is more than 1e8 steps"},
        // A full disk once gave exit 0 and a log cut short.
        BadInput{"log_on_a_full_disk",
                 {"sim", "--world", "hall", "--script", "{dir}/s.csv", "--log", "/dev/full"},
                 {{"s.csv", kScript}},
                 "/dev/full:log: cannot write the run log: No space left on device"}),
    ParamName{});

}  // namespace
}  // namespace dome::test
