// End-to-end tests of `dome occupant` (thesis section 3.3, Table 3.5).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(OccupantCli, ReproducesTable35) {
  const auto j = json_of(run_dome({"occupant", "--json"}));
  EXPECT_NEAR(j["mass_kg"].get<double>(), 124.9, 0.02);
  EXPECT_NEAR(j["com_m"][1].get<double>(), -0.1838, 0.001);  // eq. 3.5a
  EXPECT_NEAR(j["com_m"][2].get<double>(), 0.1128, 0.001);
  EXPECT_NEAR(j["yaw_inertia_kgm2"].get<double>(), 8.345, 0.02 * 8.345);  // eq. 3.5b, SPEC §9
  EXPECT_EQ(j["yaw_inertia_kgm2"], j["inertia_kgm2"][1][1]);
  EXPECT_NEAR(j["occupant_inertia_kgm2"][1][1].get<double>(), 2.79, 0.02);  // Table 3.4 summed
  EXPECT_TRUE(j.contains("occupant_com_m"));
}

TEST(OccupantCli, OwnSubjectScales) {
  const RunResult a = run_dome({"occupant", "--json"});
  const RunResult b = run_dome({"occupant", "--mass", "123.8", "--json"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(jb["occupant_inertia_kgm2"][i][i].get<double>(),
                2 * ja["occupant_inertia_kgm2"][i][i].get<double>(), 1e-9);
  // A heavier chassis moves the common CoM towards the chassis's (y = -0.3742).
  const RunResult c = run_dome({"occupant", "--chassis-mass", "100", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_LT(nlohmann::json::parse(c.out)["com_m"][1].get<double>(), -0.1838 - 0.02);
}

BadInput occupant_case(const char* name, std::vector<std::string> extra, const char* expect) {
  std::vector<std::string> args = {"occupant", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, {}, expect};
}

class OccupantBadInput : public BadInputTest {};
TEST_P(OccupantBadInput, ExitsTwoWithOneLine) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, OccupantBadInput,
    ::testing::Values(occupant_case("negative_mass", {"--mass=-60"}, "--mass: must be a positive body mass"),
                      occupant_case("negative_height", {"--height=-1.7"},
                                    "--height: must be a positive body height"),
                      occupant_case("zero_chassis", {"--chassis-mass", "0"}, "--chassis-mass"),
                      occupant_case("short_com", {"--occupant-com", "0", "0.1"}, "--occupant-com"),
                      occupant_case("text_height", {"--height", "tall"}, "--height")),
    ParamName{});

}  // namespace
}  // namespace dome::test
