// Every options struct of optimise validates itself and names the field it rejects.
#include <cmath>

#include "optimise/size_distance.h"
#include "optimise/subject_objective.h"
#include "optimise/subject_optimiser.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

using test::expect_defaults_valid;
using test::expect_rejects;

TEST(OptimiseOptions, DefaultsAreValidAndBadValuesNameTheirField) {
  expect_defaults_valid<SubjectOptions>();
  expect_defaults_valid<ObjectiveOptions>();
  expect_defaults_valid<SizeOptions>();
  expect_rejects<SubjectOptions>([](auto& o) { o.bound = 1.0; }, "bound");
  expect_rejects<SubjectOptions>([](auto& o) { o.starts = 0; }, "starts");
  expect_rejects<SubjectOptions>([](auto& o) { o.xtol_abs = std::nan(""); }, "xtol_abs");
  expect_rejects<ObjectiveOptions>([](auto& o) { o.lost_penalty_rad = -0.1; }, "lost_penalty_rad");
  expect_rejects<SizeOptions>([](auto& o) { o.angle_sigma_rad = 0; }, "angle_sigma_rad");
  expect_rejects<SizeOptions>([](auto& o) { o.max_relative_sensitivity = std::nan(""); },
                              "max_relative_sensitivity");
}

}  // namespace
}  // namespace dome
