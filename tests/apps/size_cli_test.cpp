// End-to-end tests of `dome size` (SPEC §8, §11).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

const std::string kExample = std::string(DOME_SOURCE_DIR) + "/testdata/size/box1_corners.csv";

TEST(SizeCli, ExampleGivesTheThesisBox) {
  // Box 1 of SPEC §8: 1.024 x 0.200 x 0.512 m at 1.874 m; angles given to 1e-6 degrees.
  const auto j = json_of(run_dome({"size", "--corners", kExample, "--front-distance", "1.874", "--json"}));
  ASSERT_TRUE(j["edges"].is_array());
  // Six corners: FL*, FR*, *LT, *RT, F*T, F*B, R*T.
  EXPECT_EQ(j["edges"].size(), 7u);
  for (const auto& e : j["edges"]) {
    ASSERT_TRUE(e.contains("edge") && e.contains("kind") && e.contains("length_m") &&
                e.contains("distance_m"));
    const std::string kind = e["kind"];
    const double truth = kind == "height" ? 0.200 : kind == "length" ? 0.512 : 1.024;
    EXPECT_NEAR(e["length_m"].get<double>(), truth, 1e-4) << e.dump();
    EXPECT_FALSE(e["ill_conditioned"].get<bool>());
  }
  const RunResult d = run_dome({"size", "--corners", kExample, "--box", "1.024,0.2,0.512", "--json"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const nlohmann::json with_box = nlohmann::json::parse(d.out);  // kept: the loop's range refers into it
  for (const auto& e : with_box["edges"]) {
    const double truth = e["face"] == "rear" ? 2.386 : 1.874;
    EXPECT_NEAR(e["distance_m"].get<double>(), truth, 1e-3) << e.dump();
  }
  // A readable table without --json.
  const RunResult t = run_dome({"size", "--corners", kExample, "--front-distance", "1.874"});
  ASSERT_EQ(t.exit_code, 0);
  EXPECT_NE(t.out.find("F*T"), std::string::npos);
}

TEST(SizeCli, WritesCsvRows) {
  TempDir dir;
  const RunResult r =
      run_dome({"size", "--corners", kExample, "--front-distance", "1.874", "--out", dir.file("t.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("t.csv")));
}

const char* kGood = "corner,azimuth_deg,elevation_deg\nFLT,-10,-20\nFLB,-10,-30\n";

BadInput size_case(const char* name, const char* csv, std::vector<std::string> extra, const char* expect) {
  std::vector<std::string> args = {"size", "--corners", "{dir}/c.csv", "--out", "{dir}/out.csv"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, {{"c.csv", csv}}, expect};
}

class SizeBadInput : public BadInputTest {};
TEST_P(SizeBadInput, ExitsTwoWithOneLineAndNoOutput) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, SizeBadInput,
    ::testing::Values(
        size_case("no_edge", "corner,azimuth_deg,elevation_deg\nFLT,-10,-20\nRRB,10,-30\n",
                  {"--front-distance", "2"}, "c.csv:corners: no edge has both of its corners"),
        size_case("unseeable_azimuth", "corner,azimuth_deg,elevation_deg\nFLT,-10,-20\nFLB,120,-30\n",
                  {"--front-distance", "2"},
                  "c.csv:3: azimuth_deg: corner FLB at azimuth 120 deg cannot be seen"),
        size_case("unseeable_elevation", "corner,azimuth_deg,elevation_deg\nFLT,-10,-95\n",
                  {"--front-distance", "2"}, "c.csv:2: elevation_deg"),
        size_case("unknown_corner", "corner,azimuth_deg,elevation_deg\nFXT,-10,-20\n",
                  {"--front-distance", "2"}, "c.csv:2: corner: unknown corner 'FXT'"),
        size_case("repeated_corner", "corner,azimuth_deg,elevation_deg\nFLT,-10,-20\nFLT,-11,-20\n",
                  {"--front-distance", "2"}, "c.csv:3: corner: corner FLT given twice"),
        size_case("bad_header", "corner,az,elevation_deg\nFLT,-10,-20\n", {"--front-distance", "2"},
                  "c.csv:1:"),
        size_case("text_angle", "corner,azimuth_deg,elevation_deg\nFLT,abc,-20\n", {"--front-distance", "2"},
                  "c.csv:2: azimuth_deg"),
        size_case("both_modes", kGood, {"--front-distance", "2", "--box", "1,1,1"}, "exactly one of"),
        size_case("neither_mode", kGood, {}, "exactly one of"),
        size_case("negative_distance", kGood, {"--front-distance=-2"},
                  "--front-distance: must be a positive"),
        size_case("bad_box", kGood, {"--box", "1,1"}, "--box: expected three positive lengths")),
    ParamName{});

}  // namespace
}  // namespace dome::test
