// End-to-end tests of `dome subject` (SPEC §6, §11).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

const std::string kSurvey = std::string(DOME_SOURCE_DIR) + "/testdata/survey/survey.json";
const std::string kTruth = std::string(DOME_SOURCE_DIR) + "/testdata/survey/truth.json";

// One lens fit shared by the tests of this file.
const std::string& lens_file() {
  static TempDir dir;
  static const std::string path = [] {
    const std::string p = dir.file("lens.json");
    const RunResult r = run_dome({"lens", "fit", "--survey", kSurvey, "--out", p});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

TEST(SubjectCli, MountModeIdealLensGivesGeometricSettings) {
  const auto j =
      json_of(run_dome({"subject", "--bar", "0.40", "--rail", "0.05", "--eye-height", "1.2", "--json"}));
  for (const char* key :
       {"EY", "EZ", "LY", "LZ", "mean_error_rad", "lost", "geometric_error_rad", "exact_error_rad"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // SPEC §6: EY = (1.2 - 0.570)/R, LY = (0.40 - 0.479)/R, LZ = -(0.496 - 0.05)/R, EZ = LZ + 0.30.
  const auto full = j["settings_full"];
  EXPECT_NEAR(full[0].get<double>(), 0.63, 1e-4);
  EXPECT_NEAR(full[1].get<double>(), -0.146, 1e-4);
  EXPECT_NEAR(full[2].get<double>(), -0.079, 1e-4);
  EXPECT_NEAR(full[3].get<double>(), -0.446, 1e-4);
  EXPECT_LT(j["mean_error_full_rad"].get<double>(), 1e-6);
  EXPECT_EQ(j["lost"], 0);
}

TEST(SubjectCli, SyntheticLensOptimisedBeatsGeometricAndExactBeatsBoth) {
  TempDir dir;
  const RunResult r = run_dome({"subject", "--lens", lens_file(), "--setup", "low", "--truth", kTruth,
                                "--sweep", "0.5:1.4:0.3", "--table", dir.file("t.csv"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::json::parse(r.out)["rows"];
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    EXPECT_LT(row["mean_error_rad"].get<double>(), row["geometric_error_rad"].get<double>()) << row.dump();
    EXPECT_EQ(row["exact_error_judged_by"], "truth");
    EXPECT_LE(row["exact_error_rad"].get<double>(), 0.1 * row["optimised_error_truth_rad"].get<double>())
        << row.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("t.csv")));
}

// "LENS" stands for the lens fitted once for the suite.
BadInput subject_case(const char* name, std::vector<std::string> extra, const char* expect) {
  std::vector<std::string> args = {"subject", "--out", "{dir}/p.json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, {}, expect};
}

class SubjectBadInput : public BadInputTest {};
TEST_P(SubjectBadInput, ExitsTwoWithOneLineAndNoOutput) {
  expect_bad_case(GetParam(), {{"LENS", lens_file()}});
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SubjectBadInput,
    ::testing::Values(
        subject_case("eye_outside_dome", {"--bar", "0.4", "--rail", "0.05", "--eye-height", "1.7"},
                     "--eye-height: eye level 1.7"),
        subject_case("eye_ahead_of_lens",
                     {"--bar", "0.4", "--rail", "0.05", "--eye-height", "1.2", "--eye-distance=-0.1"},
                     "--eye-distance: the eye must sit behind the lens"),
        // NaN once meant "not given" and fell back to the profile's distance.
        subject_case("eye_distance_nan",
                     {"--bar", "0.4", "--rail", "0.05", "--eye-height", "1.2", "--eye-distance=nan"},
                     "--eye-distance: expected a finite number, got 'nan'"),
        subject_case("other_frame_size",
                     {"--lens", "LENS", "--setup", "low", "--eye-height", "1.2", "--width", "1920"},
                     "frame: the lens was calibrated for a 1024 x 768 frame"),
        subject_case("unknown_setup", {"--lens", "LENS", "--setup", "nope", "--eye-height", "1.2"}, "setup"),
        subject_case("setup_without_lens", {"--setup", "low", "--eye-height", "1.2"}, "--lens"),
        subject_case("no_position", {"--eye-height", "1.2"}, "--setup"),
        subject_case("sweep_of_endless_levels", {"--bar", "0.4", "--rail", "0.05", "--sweep=0.5:0.5:1e-300"},
                     "--sweep: '0.5:0.5:1e-300' gives more than 1000 eye levels"),
        subject_case("bad_method", {"--bar", "0.4", "--rail", "0.05", "--eye-height", "1.2", "--method", "x"},
                     "--method")),
    ParamName{});

}  // namespace
}  // namespace dome::test
