#pragma once
// Synthetic theodolite surveys from a known "true" lens (SPEC §4 "Synthetic
// truth"): the defects the thesis found (angle of view below 180°, image
// lower than the ideal, compression growing towards the periphery, a slight
// roll) plus a small local defect that no parametric lens describes (what
// the LWM is for); two setups (the thesis's "low" and "high"
// projector positions, Fig. 4.11), each reading one of the two complementary
// grids (Fig. 4.10); 10" reading noise; millimetre and tenth-of-a-degree
// errors in the nominal readings of the poses.
//
// The generator writes survey.json + one CSV per setup + truth.json (the true
// lens and the true poses), so calibrations can be judged on pixels that were
// not survey points.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calib/parametric_lens.h"
#include "projection/frame_geometry.h"
#include "projection/lens_model.h"
#include "projection/lens_pose.h"

namespace dome {

struct TrueLensParams {
  // 165° angle of view, compression towards the edge, image 3 % of the radius
  // lower, 1° roll, 0.5 % aspect error.
  ParametricLensParams parametric{0.975, -0.045, -0.0133, 0.004, -0.03, 0.0174533, 1.005};
  // A local defect added to (a, b) (SPEC §4 ideal-equivalent coordinates), a
  // bump no parametric lens describes (what the LWM is for):
  //   g = exp(-((u - 0.4)^2 + (v - 0.3)^2) / (2 * 0.12^2)),
  //   da = amplitude * g,  db = -0.6 * amplitude * g
  double defect_amplitude = 0.002;  // normalised units: 3.1 mrad (+1.9 mrad) at the bump's centre
};

// The true defective lens (valid inside the image circle).
class TrueLens final : public LensModel {
 public:
  TrueLens(const FrameGeometry& frame, const TrueLensParams& params) : frame_(frame), params_(params) {}
  const FrameGeometry& frame() const override { return frame_; }
  const TrueLensParams& params() const { return params_; }
  std::optional<Eigen::Vector3d> ray_from_pixel(const Eigen::Vector2d& pixel) const override;

 private:
  FrameGeometry frame_;
  TrueLensParams params_;
};

struct TrueSetup {
  std::string name;
  LensPose pose;                                          // true lens pose
  Eigen::Vector3d theodolite_m = Eigen::Vector3d::Zero();  // true theodolite position
};

// truth.json: {"format": "dome-survey-truth", "version": 1, "frame", "dome": {"radius_m"},
//   "lens": {"parametric": {...}, "defect_amplitude"}, "setups": [{"name", "lens_m",
//   "lens_pitch_deg", "lens_roll_deg", "lens_yaw_deg", "theodolite_m"}], "options": {...}}
struct SurveyTruth {
  FrameGeometry frame;
  double radius_m = 1.0;
  TrueLensParams lens_params;
  std::vector<TrueSetup> setups;

  std::shared_ptr<const TrueLens> lens() const { return std::make_shared<TrueLens>(frame, lens_params); }
  // Throws InputError(file, 0, "setup", ...) for an unknown name.
  const TrueSetup& setup(const std::string& name, const std::string& file = "truth.json") const;
};

SurveyTruth read_survey_truth(const std::string& path);
SurveyTruth survey_truth_from_json(const nlohmann::json& j, const std::string& file);
nlohmann::json to_json(const SurveyTruth& truth);

struct SyntheticSurveyOptions {
  std::uint64_t seed = 1;
  double noise_arcsec = 10.0;        // theodolite reading noise (one sigma), both angles
  double position_error_mm = 3.0;    // nominal-reading error of lens and theodolite positions (sigma, per axis)
  double angle_error_deg = 0.3;      // nominal-reading error of pitch, roll and yaw (sigma)
  int grid_spacing_px = 64;          // grid line spacing; the two grids are offset by half of it
  double rim_distance_m = 0.40;      // only points ahead of the plane z = -rim_distance_m are on the screen
  double radius_m = 1.0;
  FrameGeometry frame;
  TrueLensParams lens;
  // Readings to corrupt deliberately (a mistyped angle): this many in the first
  // setup get `outlier_deg` added to the azimuth.
  int outliers = 0;
  double outlier_deg = 1.0;
};

struct SyntheticSurvey {
  SurveyTruth truth;
  nlohmann::json survey_json;                  // survey.json contents (points_csv names relative)
  std::vector<std::string> csv_names;          // per setup
  std::vector<std::string> csv_texts;          // per setup, x_px,y_px,azimuth_deg,elevation_deg
};

// Nominal (true before errors) setups: "low" (lens low, pitched up to fill
// the dome) and "high" (raised, leaving room for the legs), as in Fig. 4.11.
std::vector<TrueSetup> nominal_synthetic_setups();

SyntheticSurvey make_synthetic_survey(const SyntheticSurveyOptions& options);
// Writes survey.json, <setup>.csv and truth.json into `folder` (atomically,
// each file); returns the survey.json path.
std::string write_synthetic_survey(const SyntheticSurvey& survey, const std::string& folder);

// Pixels for judging a calibration: a regular grid offset from both survey
// grids (so none is a survey point), inside the image circle and the frame.
std::vector<Eigen::Vector2d> held_out_pixels(const FrameGeometry& frame, int spacing_px = 64);

}  // namespace dome
