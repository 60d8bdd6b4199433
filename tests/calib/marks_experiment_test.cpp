// Tests of the validation of the sweet-spot model (SPEC §5) and of the whole
// experiment, against the renderer's truth and the figures of issue 4.
#include "calib/marks_experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "projection/core/error.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

TEST(MarksExperiment, SweepHas82SettingsOfWhichTwoLeaveTheSphere) {
  std::vector<SweetSpotSettings> skipped;
  const auto s = sweep_settings({{0, 0, 0, 0}, {0.43, -0.28, 0, -0.6}}, 0.1, 5, &skipped);
  EXPECT_EQ(s.size() + skipped.size(), 82u);
  ASSERT_EQ(skipped.size(), 2u);  // LZ = -1.0 and -1.1: the lens on or beyond the screen
  EXPECT_NEAR(skipped[0].lz, -1.1, 1e-9);
  EXPECT_NEAR(skipped[1].lz, -1.0, 1e-9);
}

TEST(MarksExperiment, FitLineMatchesHandComputedRegression) {
  const RegressionFit f = fit_line({0, 1, 2, 3}, {1, 3, 5, 7.5});
  // slope = Sxy/Sxx = 10.75/5, intercept = 4.125 - 2.15*1.5.
  EXPECT_NEAR(f.slope, 2.15, 1e-12);
  EXPECT_NEAR(f.intercept, 0.9, 1e-12);
  EXPECT_GT(f.r2, 0.99);
  EXPECT_LT(f.r2, 1.0);
}

// The whole experiment (the only heavy test here, ~6 s CPU in Release):
// SPEC §5's 80 valid frames rendered, stitched, extracted, matched and
// predicted with F; scored against the renderer's truth (issue 4's figures).
TEST(MarksExperiment, MeetsTheFiguresOfIssue4) {
  const MarksExperiment e = run_marks_experiment(MarksExperimentOptions{});
  const MarksValidation& v = e.validation;
  EXPECT_EQ(v.frames.size(), 80u);
  EXPECT_EQ(e.skipped.size(), 2u);
  // The thesis's 3988 positions. The 80 frames hold 4026 marks that the
  // reference frame also shows (the most any matching can label); the
  // matching labels 4009 (measured).
  EXPECT_GE(v.positions.size(), 3988u);
  EXPECT_GE(static_cast<double>(v.positions.size()), 0.99 * v.positions_possible);
  EXPECT_LT(v.mean_px, 0.5);
  EXPECT_LT(v.max_px, 2.0);  // no mislabelled mark far from its prediction (measured 1.66)
  EXPECT_GE(v.fit_x.r2, 0.9999);
  EXPECT_GE(v.fit_y.r2, 0.9999);
  EXPECT_NEAR(v.fit_x.slope, 1.0, 0.001);
  EXPECT_NEAR(v.fit_y.slope, 1.0, 0.001);
  EXPECT_GE(v.labelled_correct, 0.99);
  int assisted = 0;
  for (const MarksFrameSummary& f : v.frames) assisted += f.model_assisted;
  // The bridge, and EY 0.93 of the second start, where too few marks are
  // left for any registration to be checked (measured: those two).
  EXPECT_LE(assisted, 2);
}

// Coarser anti-aliasing (2 x 2 rays per pixel) changes the far marks enough
// that at EZ -0.68 -> -0.78 of the second start the registration locks onto
// the marks shifted by one along their lines; the tracks along the sweep
// catch it (measured before they did: R^2 0.99950, max 163 px).
TEST(MarksExperiment, CoarserAntiAliasingStillLabelsEveryFrameRight) {
  MarksExperimentOptions o;
  o.render.supersampling = 2;
  const MarksValidation v = run_marks_experiment(o).validation;
  EXPECT_GE(v.fit_x.r2, 0.9999);
  EXPECT_GE(v.fit_y.r2, 0.9999);
  EXPECT_LT(v.max_px, 2.5);  // measured 1.85
  EXPECT_GE(v.labelled_correct, 0.99);
  EXPECT_GE(static_cast<double>(v.positions.size()), 0.99 * v.positions_possible);
}

// The experiment's options are checked before anything is rendered, and
// the error names the field; the one frame geometry is the validation's.
TEST(MarksExperiment, OptionsNameTheFieldTheyReject) {
  EXPECT_EQ(test::rejected_field(MarksExperimentOptions{}), "");
  MarksExperimentOptions o;
  o.steps = 21;
  EXPECT_EQ(test::rejected_field(o), "steps");
  o = {};
  o.face_px = 0;
  EXPECT_EQ(test::rejected_field(o), "face_px");
  o = {};
  o.render.supersampling = 0;
  EXPECT_EQ(test::rejected_field(o), "supersampling");
  o = {};
  o.corridor.mark_spacing_m = -1;
  EXPECT_EQ(test::rejected_field(o), "mark_spacing_m");
  o = {};
  o.starts.push_back({0, 0, 0, 1.0});  // the lens on the screen
  EXPECT_EQ(test::rejected_field(o), "starts");
  o = {};
  o.validation.extraction.frame.width = 0;
  EXPECT_EQ(test::rejected_field(o), "width");
  EXPECT_THROW(run_marks_experiment(o), InputError);
}

TEST(MarksExperiment, ValidationOptionsNameTheFieldTheyReject) {
  EXPECT_EQ(test::rejected_field(MarksValidationOptions{}), "");
  MarksValidationOptions o;
  o.step_tolerance = 0.05;  // half a step: a step could pass for none
  EXPECT_EQ(test::rejected_field(o), "step_tolerance");
  o = {};
  o.settings_tolerance = 1e-5;  // looser than a step's tolerance
  EXPECT_EQ(test::rejected_field(o), "settings_tolerance");
  o = {};
  o.min_checked_matches = -1;
  EXPECT_EQ(test::rejected_field(o), "min_checked_matches");
  o = {};
  o.track_neighbours = 4;  // no middle step
  EXPECT_EQ(test::rejected_field(o), "track_neighbours");
  o = {};
  o.track_disagreement = 0.5;
  EXPECT_EQ(test::rejected_field(o), "track_disagreement");
  o = {};
  o.track_matched_denominator = 0;
  EXPECT_EQ(test::rejected_field(o), "track_matched_denominator");
  o = {};
  o.track_matched_numerator = 11;  // 11/10: more than the plain match
  EXPECT_EQ(test::rejected_field(o), "track_matched_numerator");
  o = {};
  o.bridge_from = {0, 0, 0, 1.0};  // the lens on the screen
  EXPECT_EQ(test::rejected_field(o), "bridge_from");
  o = {};
  o.matching.leftover_rounds = 0;  // the matcher's own options are checked too
  EXPECT_EQ(test::rejected_field(o), "leftover_rounds");
}

TEST(MarksExperiment, RejectsFramesWithoutReferenceOrOfDifferentSizes) {
  MarksValidationOptions o;
  const cv::Mat a(768, 1024, CV_8U, cv::Scalar(0));
  EXPECT_THROW(validate_marks({{"a.png", {0.1, 0, 0, 0}, a}}, o), InputError);
  EXPECT_THROW(
      validate_marks({{"a.png", {0, 0, 0, 0}, a}, {"b.png", {0.1, 0, 0, 0}, cv::Mat(10, 10, CV_8U)}}, o),
      InputError);
  EXPECT_THROW(validate_marks({{"a.png", {0, 0, 0, 0}, cv::Mat()}}, o), InputError);
}

}  // namespace
}  // namespace dome
