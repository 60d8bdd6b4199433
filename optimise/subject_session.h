#pragma once
// One subject, start to finish (SPEC §6, §7b): the positions, the landmarks,
// the optimised settings, the exact warp, and every figure the clinician and
// the acceptance checks read. When the true lens and pose are known (a
// synthetic survey's truth), each drawing is also judged against them: the
// fitted model cannot judge itself.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/corridor.h"
#include "optimise/subject_objective.h"
#include "optimise/subject_optimiser.h"
#include "projection/dome_profile.h"
#include "projection/lens_model.h"
#include "projection/lens_pose.h"

namespace dome {

struct SubjectInputs {
  DomeProfile profile;
  std::shared_ptr<const LensModel> lens;  // the calibrated lens (what the stitcher knows)
  LensPose pose;                          // its pose: a setup's refined pose, or the mount's
  double eye_level_m = 1.2;               // eye above the floor
  double eye_distance_m = 0.30;           // eye behind the lens (SPEC §11 default: the profile's)
  // The truth, when known (synthetic survey): judges every drawing.
  std::shared_ptr<const LensModel> true_lens;
  std::optional<LensPose> true_pose;
  CorridorOptions corridor;               // the landmark scene; its eye height is set from eye_level_m
};

struct SubjectReport {
  Eigen::Vector3d eye_m = Eigen::Vector3d::Zero();
  std::vector<Landmark> landmarks;  // the marks a perfect display shows this subject
  SubjectResult result;             // optimiser output, judged by the calibrated model
  Evaluation exact_model;           // exact warp judged by the model (zero up to the inverse's tolerance)
  bool truth_known = false;
  Evaluation geometric_truth, optimised_truth, exact_truth;  // judged by the truth (when known)
  // Exact mode's mean landmark error: judged by the truth when known, else by
  // the model.
  double exact_error_rad() const {
    return truth_known ? exact_truth.mean_error_rad : exact_model.mean_error_rad;
  }
};

// Throws InputError for an eye outside the dome or not behind the lens, or a
// lens whose frame differs from the truth's.
SubjectReport run_subject(const SubjectInputs& inputs, const SubjectOptions& options = {});

}  // namespace dome
