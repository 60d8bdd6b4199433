#include "optimise/subject_objective.h"

#include <cmath>

#include "projection/core/error.h"
#include "projection/ideal_lens.h"

namespace dome {

std::vector<Landmark> landmarks_from_directions(const FrameGeometry& frame,
                                                const std::vector<Eigen::Vector3d>& directions,
                                                const std::vector<int>& ids) {
  std::vector<Landmark> out;
  out.reserve(directions.size());
  for (size_t i = 0; i < directions.size(); ++i) {
    Landmark m;
    m.direction = directions[i].normalized();
    m.desired = azel_from_direction(m.direction);
    m.reference_px = pixel_from_ray(frame, m.direction);  // camera axes = dome axes (SPEC §6)
    m.id = i < ids.size() ? ids[i] : static_cast<int>(i);
    out.push_back(m);
  }
  return out;
}

void ObjectiveOptions::validate() const {
  if (!(lost_penalty_rad >= 0) || !std::isfinite(lost_penalty_rad)) {
    throw InputError("", 0, "lost_penalty_rad", "must be a non-negative angle in rad");
  }
}

SubjectObjective::SubjectObjective(const FrameGeometry& frame, const std::vector<Landmark>& landmarks,
                                   const ObservationModel& observer, const ObjectiveOptions& options)
    : frame_(frame), landmarks_(&landmarks), observer_(&observer), options_(options) {
  options_.validate();
}

double SubjectObjective::cost(const SweetSpotSettings& s) const {
  const SweetSpotMap map(frame_, s);
  double sum = 0.0;
  for (const Landmark& m : *landmarks_) {
    const MappedPixel p = map.frame_from_reference(m.reference_px);
    const auto seen = p.visible ? observer_->observed_from_pixel(p.pixel) : std::nullopt;
    sum += seen ? azel_distance(azel_from_direction(*seen), m.desired) : options_.lost_penalty_rad;
  }
  return sum;
}

Evaluation SubjectObjective::evaluate(const SweetSpotSettings& s, bool detail) const {
  const SweetSpotMap map(frame_, s);
  std::vector<std::optional<Eigen::Vector2d>> drawn(landmarks_->size());
  for (size_t i = 0; i < drawn.size(); ++i) {
    const MappedPixel p = map.frame_from_reference((*landmarks_)[i].reference_px);
    if (p.visible) drawn[i] = p.pixel;
  }
  Evaluation e = evaluate_drawn(drawn);
  if (!detail) e.marks.clear();
  return e;
}

Evaluation SubjectObjective::evaluate_drawn(const std::vector<std::optional<Eigen::Vector2d>>& drawn) const {
  Evaluation e;
  e.marks.resize(landmarks_->size());
  double sum_error = 0.0;
  for (size_t i = 0; i < landmarks_->size(); ++i) {
    LandmarkObservation& o = e.marks[i];
    o.drawn_px = i < drawn.size() ? drawn[i] : std::nullopt;
    const auto seen = o.drawn_px ? observer_->observed_from_pixel(*o.drawn_px) : std::nullopt;
    if (!seen) {
      ++e.lost;
      continue;
    }
    o.observed = azel_from_direction(*seen);
    o.error_rad = azel_distance(*o.observed, (*landmarks_)[i].desired);
    sum_error += o.error_rad;
    ++e.kept;
  }
  e.objective = sum_error + options_.lost_penalty_rad * e.lost;
  e.mean_error_rad = e.kept > 0 ? sum_error / e.kept : 0.0;
  return e;
}

}  // namespace dome
