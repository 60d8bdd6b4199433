// End-to-end tests of `dome bci-study`: bad grids exit 2 with one line and
// write nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

struct BadGrid {
  const char* name;
  const char* flag;
  const char* value;
  const char* expect;
};
void PrintTo(const BadGrid& c, std::ostream* os) { *os << c.name; }
class BciStudyBadGrid : public ::testing::TestWithParam<BadGrid> {};

TEST_P(BciStudyBadGrid, ExitsTwoWithOneLineAndNoOutput) {
  TempDir dir;
  const std::string out = dir.file("study");
  const RunResult r = run_dome({"bci-study", std::string(GetParam().flag) + "=" + GetParam().value, "--out", out});
  expect_bad_input(r, GetParam().expect);
  EXPECT_FALSE(std::filesystem::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BciStudyBadGrid,
    ::testing::Values(BadGrid{"error_above_one", "--errors", "0,1.5", "--errors[1]: must be in [0, 1]"},
                      BadGrid{"error_negative", "--errors", "-0.1", "--errors[0]: must be in [0, 1]"},
                      BadGrid{"error_text", "--errors", "0,abc", "--errors: expected numbers separated by ','"},
                      BadGrid{"delay_negative", "--delays", "-1", "--delays[0]"},
                      BadGrid{"speed_zero", "--speeds", "0", "--speeds[0]"},
                      BadGrid{"runs_zero", "--runs", "0", "--runs"}),
    ParamName{});

}  // namespace
}  // namespace dome::test
