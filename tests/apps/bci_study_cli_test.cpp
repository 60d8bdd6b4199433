// End-to-end tests of `dome bci-study`: bad grids exit 2 with one line and
// write nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

BadInput grid_case(const char* name, const char* flag, const char* value, const char* expect) {
  return {name, {"bci-study", std::string(flag) + "=" + value, "--out", "{dir}/study"}, {}, expect};
}

class BciStudyBadGrid : public BadInputTest {};
TEST_P(BciStudyBadGrid, ExitsTwoWithOneLineAndNoOutput) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, BciStudyBadGrid,
    ::testing::Values(grid_case("error_above_one", "--errors", "0,1.5", "--errors[1]: must be in [0, 1]"),
                      grid_case("error_negative", "--errors", "-0.1", "--errors[0]: must be in [0, 1]"),
                      grid_case("error_text", "--errors", "0,abc",
                                "--errors: expected numbers separated by ','"),
                      grid_case("delay_negative", "--delays", "-1", "--delays[0]"),
                      grid_case("speed_zero", "--speeds", "0", "--speeds[0]"),
                      grid_case("runs_zero", "--runs", "0", "--runs")),
    ParamName{});

}  // namespace
}  // namespace dome::test
