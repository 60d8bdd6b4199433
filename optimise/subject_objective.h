#pragma once
// The per-subject objective of SPEC §6 (thesis section 4.4): for landmarks
// with desired directions (seen from the subject's eye), how far from those
// directions a drawing shows them, through a lens seen by an observer.
//
//   J(s) = sum over kept marks of |(az, el)_observed - (az, el)_desired|
//          + lost_penalty_rad * (number lost)
//
// Under SPIClops settings s a mark is drawn at p = F(p0; s), p0 the ideal
// pixel of its desired direction (sweet_spot.h); it is lost when F does not
// draw it or the observer loses the pixel (observation_model.h). Any other
// drawing (the exact warp) is judged the same way from its drawn pixels.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "optimise/observation_model.h"
#include "projection/angles.h"
#include "projection/frame_geometry.h"
#include "projection/sweet_spot.h"

namespace dome {

struct Landmark {
  Eigen::Vector3d direction;     // desired direction from the eye (unit, dome axes)
  AzimuthElevation desired;      // the same as angles
  Eigen::Vector2d reference_px;  // ideal pixel of `direction`: where the reference frame shows it
  int id = -1;                   // the source's id (corridor mark id), -1 if none
};

// Landmarks from desired directions (any length > 0); ids in order.
std::vector<Landmark> landmarks_from_directions(const FrameGeometry& frame,
                                                const std::vector<Eigen::Vector3d>& directions,
                                                const std::vector<int>& ids = {});

struct ObjectiveOptions {
  double lost_penalty_rad = 0.5;  // SPEC §6 lambda: cost of a mark that is not shown

  // Throws InputError naming the field: the penalty finite and >= 0.
  void validate() const;
};

// One landmark as a drawing shows it.
struct LandmarkObservation {
  std::optional<Eigen::Vector2d> drawn_px;   // where the frame draws it (nothing: not drawn)
  std::optional<AzimuthElevation> observed;  // where the observer sees it (nothing: lost)
  double error_rad = 0.0;                    // azel distance when kept
};

struct Evaluation {
  double objective = 0.0;       // J
  double mean_error_rad = 0.0;  // mean over kept marks (0 when none is kept)
  int kept = 0;
  int lost = 0;
  std::vector<LandmarkObservation> marks;  // filled by the detailed evaluations only
};

class SubjectObjective {
 public:
  // Keeps references to `landmarks` and `observer` (both must outlive it).
  SubjectObjective(const FrameGeometry& frame, const std::vector<Landmark>& landmarks,
                   const ObservationModel& observer, const ObjectiveOptions& options = {});

  // J(s) without per-mark detail; allocates nothing. Settings outside the
  // sphere (|E| or |L| >= 1) throw InputError.
  double cost(const SweetSpotSettings& s) const;
  Evaluation evaluate(const SweetSpotSettings& s, bool detail = false) const;
  // Judges any drawing: drawn[i] is where landmark i is drawn (nothing: not drawn).
  Evaluation evaluate_drawn(const std::vector<std::optional<Eigen::Vector2d>>& drawn) const;

  const std::vector<Landmark>& landmarks() const { return *landmarks_; }
  const ObservationModel& observer() const { return *observer_; }
  const FrameGeometry& frame() const { return frame_; }
  const ObjectiveOptions& options() const { return options_; }

 private:
  FrameGeometry frame_;
  const std::vector<Landmark>* landmarks_;
  const ObservationModel* observer_;
  ObjectiveOptions options_;
};

}  // namespace dome
