// End-to-end tests of `dome metrics` (SPEC §10, §11).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

const char* kHeader = "t,x,y,heading,v,omega,left,right,state,event,castor_left,castor_right\n";

// A straight run along the corridor's centre line at 0.25 m offset, with two touches.
std::string straight_log() {
  std::ostringstream s;
  s << kHeader;
  const double y = 3.064 / 2 + 0.25, x0 = 0.5, x1 = 12.064 - 0.5, v = 1.0;
  const int n = 1000;
  for (int i = 0; i <= n; ++i) {
    const double t = (x1 - x0) / v * i / n;
    s << t << "," << x0 + v * t << "," << y << ",0," << v << ",0,60,60,q0,,0,0\n";
    if (i == 300 || i == 700)
      s << t << "," << x0 + v * t << "," << y << ",0," << v << ",0,60,60,q0,touch:left wall@" << x0 + v * t
        << ";3.064,0,0\n";
  }
  return s.str();
}

TEST(MetricsCli, StraightRunAtAKnownOffset) {
  TempDir dir;
  const std::string log = dir.write("run.csv", straight_log());
  const RunResult r =
      run_dome({"metrics", "--log", log, "--world", "corridor", "--maps", dir.file("maps.json"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["mean_centre_distance_m"].get<double>(), 0.25, 1e-6);
  EXPECT_NEAR(j["path_length_m"].get<double>(), 11.064, 1e-6);
  EXPECT_NEAR(j["time_s"].get<double>(), 11.064, 1e-9);
  EXPECT_NEAR(j["mean_speed_m_s"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["collisions"], 2);
  EXPECT_TRUE(std::filesystem::exists(dir.file("maps.json")));
}

const char* kLog =
    "t,x,y,heading,v,omega,left,right,state,event\n0,1,1,0,0,0,0,0,q0,\n0.1,1,1,0,0,0,0,0,q0,\n";

BadInput metrics_case(const char* name, const char* log, const char* world, const char* expect) {
  BadInput c{name,
             {"metrics", "--log", "{dir}/run.csv", "--world", world ? "{dir}/w.json" : "corridor", "--maps",
              "{dir}/maps.json"},
             {{"run.csv", log}},
             expect};
  if (world) c.files.emplace_back("w.json", world);
  return c;
}

class MetricsBadInput : public BadInputTest {};
TEST_P(MetricsBadInput, ExitsTwoWithOneLineAndNoOutput) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, MetricsBadInput,
    ::testing::Values(
        metrics_case("text_in_log",
                     "t,x,y,heading,v,omega,left,right,state,event\n0,1,1,0,0,0,0,0,q0,\n0.1,1,zz,0,0,0,0,0,"
                     "q0,\n0.2,1,1,0,0,0,0,0,q0,\n",
                     nullptr, "run.csv:3: y: expected a finite number, got 'zz'"),
        metrics_case(
            "time_backwards",
            "t,x,y,heading,v,omega,left,right,state,event\n1,1,1,0,0,0,0,0,q0,\n0.5,1,1,0,0,0,0,0,q0,\n",
            nullptr, "run.csv:3: t: time goes backwards"),
        metrics_case("missing_column", "t,x,y\n0,1,1\n", nullptr, "run.csv:1: heading: missing column"),
        metrics_case("world_missing_field",
                     "t,x,y,heading,v,omega,left,right,state,event\n0,1,1,0,0,0,0,0,q0,\n",
                     "{\n  \"name\": \"w\",\n  \"walls\": [],\n  \"starts\": [{\"name\": \"a\", \"pose\": "
                     "[1, 1, 0]}]\n}\n",
                     "w.json:1: bounds: missing field"),
        metrics_case(
            "self_intersecting_wall", kLog,
            "{\n  \"name\": \"w\",\n  \"bounds\": [0, 0, 5, 5],\n  \"walls\": [\n    {\"name\": \"zig\",\n"
            "     \"points\": [[0, 0], [4, 4], [4, 0], [0, 4]]}\n  ],\n"
            "  \"starts\": [{\"name\": \"a\", \"pose\": [1, 2, 0]}]\n}\n",
            "w.json:6: walls[0].points: the wall 'zig' crosses itself"),
        metrics_case("start_outside", kLog,
                     "{\n  \"name\": \"w\",\n  \"bounds\": [0, 0, 5, 5],\n  \"walls\": [],\n"
                     "  \"starts\": [\n    {\"name\": \"a\",\n     \"pose\": [7, 2, 0]}\n  ]\n}\n",
                     "w.json:7: starts[0].pose: the start 'a' is outside the world's bounds"),
        metrics_case("empty_log", "", nullptr, "run.csv: the file is empty")),
    ParamName{});

}  // namespace
}  // namespace dome::test
