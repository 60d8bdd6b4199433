// End-to-end tests of `dome statics` (SPEC §11, thesis section 3.4).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(StaticsCli, ReproducesTheThesis) {
  const RunResult r = run_dome({"statics", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["incline_ceiling_deg"].get<double>(), 17.86, 0.005);
  EXPECT_NEAR(j["incline_ceiling_torque_nm"].get<double>(), 61.97, 0.005);
  EXPECT_NEAR(j["kerb_ceiling_cm"].get<double>(), 8.12, 0.01);
  EXPECT_NEAR(j["kerb10_min_d_cm"].get<double>(), 20.49, 0.011);
  const RunResult a = run_dome({"statics", "--com-d", "0.2313", "--torque", "140", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto k = nlohmann::json::parse(a.out);
  EXPECT_NEAR(k["max_incline_deg"].get<double>(), 16.06, 0.005);
  EXPECT_NEAR(k["max_kerb_cm"].get<double>(), 11.3, 0.05);
  for (const char* key : {"incline_ceiling_deg", "incline_ceiling_torque_nm", "max_incline_deg", "kerb_ceiling_cm",
                          "max_kerb_cm"})
    EXPECT_TRUE(k.contains(key)) << key;
}

TEST(StaticsCli, WritesCurvesAndReadsAChair) {
  TempDir dir;
  const std::string chair = dir.write("c.json", "{\"preset\": \"spectraplus\", \"motor_torque_nm\": 120}\n");
  const RunResult r = run_dome({"statics", "--chair", chair, "--curves", dir.file("curves.json"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["torque_nm"], 120);
  EXPECT_TRUE(std::filesystem::exists(dir.file("curves.json")));
}

struct BadCase {
  const char* name;
  const char* chair;  // chair file contents, or nullptr
  std::vector<std::string> args;
  const char* expect;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class StaticsBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(StaticsBadInput, ExitsTwoWithOneLineAndNoOutput) {
  const BadCase& c = GetParam();
  TempDir dir;
  std::vector<std::string> args = {"statics", "--curves", dir.file("curves.json")};
  if (c.chair) args.insert(args.end(), {"--chair", dir.write("chair.json", c.chair)});
  args.insert(args.end(), c.args.begin(), c.args.end());
  const RunResult r = run_dome(args);
  expect_bad_input(r, c.expect);
  EXPECT_FALSE(std::filesystem::exists(dir.file("curves.json")));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, StaticsBadInput,
    ::testing::Values(
        BadCase{"negative_mass", "{\n  \"mass_kg\": -70\n}\n", {}, "chair.json:2: mass_kg: must be positive"},
        BadCase{"castor_ahead", "{\n  \"name\": \"x\",\n  \"castor_trail_m\": -0.03\n}\n", {},
                "chair.json:3: castor_trail_m: the castor's contact is ahead of its swivel axis"},
        BadCase{"not_json", "{\n  \"mass_kg\": 7,,\n}\n", {}, "chair.json:2: not valid JSON"},
        BadCase{"com_behind", nullptr, {"--com-d=-0.1"}, "--com-d: the centre of mass must lie between the axles"},
        BadCase{"zero_mass", nullptr, {"--mass", "0"}, "--mass: must be a positive mass"},
        BadCase{"text_torque", nullptr, {"--torque", "abc"}, "--torque"}),
    ParamName{});

}  // namespace
}  // namespace dome::test
