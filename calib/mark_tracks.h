#pragma once
// Extrapolation of mark trajectories along a sweep of settings (SPEC §5: one
// variable stepped by 0.1 at a time). Between the frames of one sweep line
// each mark moves smoothly, so where it was in the last two or three frames
// says where it will be in the next, by measurement alone, without the
// sweet-spot model. This is the prediction that label matching starts from
// on steps a homography cannot follow (LZ -0.8 -> -0.9, where the zoom
// accelerates towards the screen and a registration shifted a line of
// packed marks by one).

#include <Eigen/Core>
#include <vector>

namespace dome {

// The marks of one frame and their labels (parallel lists).
struct LabelledMarks {
  const std::vector<Eigen::Vector2d>& points;
  const std::vector<int>& labels;
};

// Where the marks of `last` will be one step further along the line through
// `before` and `last`: each mark shared with `before` continues its last
// step, to second order when `before_that` (the step before, on the same
// line) also has it; a mark not in `before` moves with the component-wise
// median of its `neighbours` nearest marks that are (an odd count, so that
// the median is a measured step; MarksValidationOptions::track_neighbours).
// One position per mark of `last`, in its order; empty when fewer than
// `neighbours` marks are shared (too few to move the others by).
std::vector<Eigen::Vector2d> extrapolate_marks(const LabelledMarks& last, const LabelledMarks& before,
                                               const LabelledMarks* before_that = nullptr,
                                               int neighbours = 3);

}  // namespace dome
