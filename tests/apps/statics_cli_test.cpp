// End-to-end tests of `dome statics` (SPEC §11, thesis section 3.4).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(StaticsCli, ReproducesTheThesis) {
  const auto j = json_of(run_dome({"statics", "--json"}));
  EXPECT_NEAR(j["incline_ceiling_deg"].get<double>(), 17.86, 0.005);
  EXPECT_NEAR(j["incline_ceiling_torque_nm"].get<double>(), 61.97, 0.005);
  EXPECT_NEAR(j["kerb_ceiling_cm"].get<double>(), 8.12, 0.01);
  EXPECT_NEAR(j["kerb10_min_d_cm"].get<double>(), 20.49, 0.011);
  const auto k = json_of(run_dome({"statics", "--com-d", "0.2313", "--torque", "140", "--json"}));
  EXPECT_NEAR(k["max_incline_deg"].get<double>(), 16.06, 0.005);
  EXPECT_NEAR(k["max_kerb_cm"].get<double>(), 11.3, 0.05);
  for (const char* key : {"incline_ceiling_deg", "incline_ceiling_torque_nm", "max_incline_deg",
                          "kerb_ceiling_cm", "max_kerb_cm"})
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

BadInput statics_case(const char* name, const char* chair, std::vector<std::string> extra,
                      const char* expect) {
  std::vector<std::string> args = {"statics", "--curves", "{dir}/curves.json"};
  std::vector<std::pair<std::string, std::string>> files;
  if (chair) {
    args.insert(args.end(), {"--chair", "{dir}/chair.json"});
    files.emplace_back("chair.json", chair);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, files, expect};
}

class StaticsBadInput : public BadInputTest {};
TEST_P(StaticsBadInput, ExitsTwoWithOneLineAndNoOutput) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, StaticsBadInput,
    ::testing::Values(
        statics_case("negative_mass", "{\n  \"mass_kg\": -70\n}\n", {},
                     "chair.json:2: mass_kg: must be positive"),
        statics_case("castor_ahead", "{\n  \"name\": \"x\",\n  \"castor_trail_m\": -0.03\n}\n", {},
                     "chair.json:3: castor_trail_m: the castor's contact is ahead of its swivel axis"),
        statics_case("not_json", "{\n  \"mass_kg\": 7,,\n}\n", {}, "chair.json:2: not valid JSON"),
        statics_case("com_behind", nullptr, {"--com-d=-0.1"},
                     "--com-d: the centre of mass must lie between the axles"),
        statics_case("zero_mass", nullptr, {"--mass", "0"}, "--mass: must be a positive mass"),
        statics_case("text_torque", nullptr, {"--torque", "abc"}, "--torque")),
    ParamName{});

}  // namespace
}  // namespace dome::test
