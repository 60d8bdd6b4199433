// Exact mode end to end (issue 6): frames stitched through the exact warp of
// a lens calibrated from the committed survey must show, through the TRUE
// lens in its TRUE pose and from the true eye, the directions that the
// direction-coded faces encode. The truth comes from the survey generator,
// not from the fitted model, so the model cannot judge itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "calib/survey.h"
#include "calib/survey_adjustment.h"
#include "optimise/mount_positions.h"
#include "projection/angles.h"
#include "projection/direction_code.h"
#include "projection/dome_profile.h"
#include "projection/exact_view_map.h"
#include "projection/sphere.h"
#include "projection/stitcher.h"
#include "projection/warp_table.h"
#include "testdata/generators/synthetic_survey.h"

namespace dome {
namespace {

const std::string kSurvey = std::string(DOME_SOURCE_DIR) + "/testdata/survey/survey.json";
const std::string kTruth = std::string(DOME_SOURCE_DIR) + "/testdata/survey/truth.json";

struct Errors {
  size_t drawn = 0;
  double mean_mrad = 0, p95_mrad = 0, max_mrad = 0;
};

// Stitches direction-coded faces through `map`, then looks at every drawn
// pixel the way the subject does: the true lens sends the pixel's light
// along its true ray, it meets the dome, and the eye sees that point.
Errors judge_by_truth(const ExactViewMap& map, const TrueLens& true_lens, const LensPose& true_pose,
                      int face_px) {
  const WarpTable table = WarpTable::build(map, face_px);
  StitchOptions options;
  options.background_rgba = {0, 0, 0, 0};  // alpha 0 decodes as background
  const Stitcher stitcher(table, options);
  CubeFaces faces = direction_faces(face_px);
  cv::Mat frame;
  stitcher.stitch(faces, frame);

  const Eigen::Matrix3d dome_from_lens = true_pose.dome_from_lens();
  std::vector<double> errors;
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const auto shown = decode_direction(frame.at<cv::Vec<uint16_t, 4>>(y, x));
      if (!shown) continue;
      const auto ray = true_lens.ray_from_pixel({x + 0.5, y + 0.5});
      if (!ray) continue;  // the true lens does not light this pixel's direction
      const Eigen::Vector3d d = (dome_from_lens * *ray).normalized();
      const Eigen::Vector3d point =
          true_pose.position_m + ray_sphere_exit_inside(true_pose.position_m, d, 1.0) * d;
      errors.push_back(angle_between(*shown, point - map.eye_m()) * 1e3);
    }
  }
  Errors e;
  e.drawn = errors.size();
  if (errors.empty()) return e;
  for (double v : errors) e.mean_mrad += v;
  e.mean_mrad /= static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  e.p95_mrad = errors[errors.size() * 95 / 100];
  e.max_mrad = errors.back();
  return e;
}

TEST(ExactStitch, DirectionCodedFramesShowTheirDirectionsThroughTheTrueLens) {
  const LensFitResult fit = fit_lens(read_survey(kSurvey));
  const SurveyTruth truth = read_survey_truth(kTruth);
  const auto true_lens = truth.lens();
  const DomeProfile profile;
  for (const std::string setup : {"low", "high"}) {
    const LensPose fitted_pose = fit.lens.setup(setup).pose;
    const LensPose& true_pose = truth.setup(setup).pose;
    for (double eye_level : {0.6, 1.2}) {
      // The eye is placed from the fitted pose, as a clinician would; the
      // same eye judges the frame.
      const Eigen::Vector3d eye = subject_eye(profile, eye_level, fitted_pose, profile.eye_behind_lens_m);
      const ExactViewMap map(fit.lens.lens, fitted_pose, eye, profile);
      const Errors e = judge_by_truth(map, *true_lens, true_pose, 256);
      SCOPED_TRACE(setup + " eye " + std::to_string(eye_level));
      EXPECT_GT(e.drawn, 200000u);
      // Calibration (held-out mean 0.2-0.35 mrad, p95 0.35-0.52 mrad, see
      // docs/LENS.md) plus the stitcher's interpolation bound at 256² faces
      // (direction_code_bound: 0.23 mrad, bilinear).
      EXPECT_LT(e.mean_mrad, 1.0);
      EXPECT_LT(e.p95_mrad, 1.5);
      RecordProperty(setup + "_" + std::to_string(static_cast<int>(eye_level * 10)) + "_mean_mrad",
                     std::to_string(e.mean_mrad));
    }
  }
}

TEST(ExactStitch, TheIdealLensAssumptionFailsTheSameCheck) {
  // The same check must be able to fail: an exact warp built on the ideal
  // lens instead of the calibrated one is off by tens of mrad.
  const LensFitResult fit = fit_lens(read_survey(kSurvey));
  const SurveyTruth truth = read_survey_truth(kTruth);
  const DomeProfile profile;
  const LensPose fitted_pose = fit.lens.setup("low").pose;
  const Eigen::Vector3d eye = subject_eye(profile, 1.2, fitted_pose, profile.eye_behind_lens_m);
  const ExactViewMap ideal(std::make_shared<IdealLensModel>(fit.lens.frame), fitted_pose, eye, profile);
  const Errors e = judge_by_truth(ideal, *truth.lens(), truth.setup("low").pose, 128);
  EXPECT_GT(e.mean_mrad, 10.0);
}

}  // namespace
}  // namespace dome
