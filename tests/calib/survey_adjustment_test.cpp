// The survey adjustment against synthetic truth (calib/survey_adjustment.h).
#include "calib/survey_adjustment.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "calib/lens_evaluation.h"
#include "testdata/generators/synthetic_survey.h"
#include "projection/angles.h"
#include "projection/lens_pose.h"

namespace dome {
namespace {

struct Fixture {
  std::filesystem::path dir;
  Survey survey;
  SurveyTruth truth;
  explicit Fixture(const SyntheticSurveyOptions& o, const std::string& name) {
    dir = std::filesystem::temp_directory_path() / ("dome_lens_" + name + "_" + std::to_string(::getpid()));
    const SyntheticSurvey s = make_synthetic_survey(o);
    survey = read_survey(write_synthetic_survey(s, dir.string()));
    truth = s.truth;
  }
  ~Fixture() { std::filesystem::remove_all(dir); }
};

TEST(SurveyAdjustment, RotationMatchesLensPose) {
  // lens_ray_of_reading inverts the forward model of the synthetic survey.
  LensPose pose;
  pose.position_m = {0.01, -0.08, -0.45};
  pose.pitch_rad = 0.14;
  pose.roll_rad = 0.02;
  pose.yaw_rad = -0.03;
  const Eigen::Vector3d ray = Eigen::Vector3d(0.3, 0.2, -0.9).normalized();
  const Eigen::Vector3d d = pose.dome_from_lens() * ray;
  const Eigen::Vector3d t(0, 0.02, -0.4);
  const Eigen::Vector3d p = pose.position_m + (-pose.position_m.dot(d) + std::sqrt(std::pow(pose.position_m.dot(d), 2) -
                                                                                    pose.position_m.squaredNorm() + 1)) * d;
  SurveyReading r;
  const AzimuthElevation ae = azel_from_direction(p - t);
  r.azimuth_rad = ae.azimuth;
  r.elevation_rad = ae.elevation;
  EXPECT_LT((*lens_ray_of_reading(r, pose, t, 1.0) - ray).norm(), 1e-12);
}

TEST(SurveyAdjustment, ExactReadingsGiveATenthOfAMilliradian) {
  SyntheticSurveyOptions o;
  o.position_error_mm = 0.0;
  o.angle_error_deg = 0.0;
  Fixture f(o, "exact");
  LensFitOptions fo;
  fo.prior_position_mm = 0.0;  // the readings are exact and the priors say so
  fo.prior_angle_deg = 0.0;
  const LensFitResult fit = fit_lens(f.survey, fo);
  const auto cmp = compare_with_truth(*fit.model, fit.lens.setups, f.truth, held_out_pixels(f.survey.frame));
  EXPECT_LT(cmp.worst_mean_mrad(), 0.1);
}

TEST(SurveyAdjustment, EachStepGains) {
  Fixture f(SyntheticSurveyOptions{}, "steps");
  const auto pixels = held_out_pixels(f.survey.frame);
  auto run = [&](bool adjust, bool parametric, bool lwm) {
    LensFitOptions o;
    o.adjust = adjust;
    o.parametric = parametric;
    o.lwm = lwm;
    o.covariance = false;
    if (!adjust) o.outlier_mrad = o.robust_loss_mrad = 0.0;  // baselines: large residuals are the point
    const LensFitResult fit = fit_lens(f.survey, o);
    return compare_with_truth(*fit.model, fit.lens.setups, f.truth, pixels).worst_mean_mrad();
  };
  const double full = run(true, true, true);
  const double ideal = run(false, false, false);
  const double no_adjust = run(false, true, true);
  EXPECT_LT(full, 1.0);
  EXPECT_GT(ideal, 30.0);  // ideal-lens assumption: tens of milliradians
  EXPECT_GT(no_adjust, 2.0);  // tape and protractor readings alone: millimetres -> milliradians
  EXPECT_GT(no_adjust, 4 * full);
}

TEST(SurveyAdjustment, PositionsWithinTwoMillimetres) {
  Fixture f(SyntheticSurveyOptions{}, "pos");
  const LensFitResult fit = fit_lens(f.survey);
  for (const auto& s : fit.lens.setups) {
    const TrueSetup& t = f.truth.setup(s.name);
    EXPECT_LT((s.pose.position_m - t.pose.position_m).norm() * 1e3, 2.0) << s.name;
    EXPECT_LT((s.theodolite_m - t.theodolite_m).norm() * 1e3, 2.0) << s.name;
    EXPECT_GT(s.sigma_lens_m.norm(), 0.0);
  }
  EXPECT_LT(fit.setup_consistency_mrad, 1.0);
}

}  // namespace
}  // namespace dome
