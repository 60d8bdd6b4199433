// Tests of the extrapolation of mark trajectories along a sweep
// (calib/mark_tracks.h) against trajectories known in closed form.
#include "calib/mark_tracks.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace dome {
namespace {

// Mark k at step t of a sweep: a quadratic trajectory, different per mark.
Eigen::Vector2d at(int k, double t) {
  const Eigen::Vector2d a(100.0 + 37.0 * k, 500.0 - 11.0 * k);
  const Eigen::Vector2d b(3.0 + k, -2.0 * k);
  const Eigen::Vector2d c(0.5 * k, 1.5);
  return a + b * t + c * t * t;
}

struct Frame {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> labels;
};

// Marks `ids` at step t, listed in the order given (labels = 100 + id, so
// that labels and list positions differ).
Frame frame(const std::vector<int>& ids, double t) {
  Frame f;
  for (int k : ids) f.points.push_back(at(k, t)), f.labels.push_back(100 + k);
  return f;
}

TEST(MarkTracks, SecondOrderContinuesQuadraticTrajectoriesExactly) {
  const Frame f1 = frame({0, 1, 2, 3, 4}, 1), f2 = frame({4, 3, 2, 1, 0}, 2), f3 = frame({2, 0, 4, 1, 3}, 3);
  const LabelledMarks before_that{f1.points, f1.labels}, before{f2.points, f2.labels},
      last{f3.points, f3.labels};
  const std::vector<Eigen::Vector2d> second = extrapolate_marks(last, before, &before_that);
  const std::vector<Eigen::Vector2d> first = extrapolate_marks(last, before);
  ASSERT_EQ(second.size(), 5u);
  ASSERT_EQ(first.size(), 5u);
  for (size_t j = 0; j < 5; ++j) {
    const int k = f3.labels[j] - 100;
    EXPECT_LT((second[j] - at(k, 4)).norm(), 1e-9) << k;
    // First order misses by the second difference, 2c.
    const Eigen::Vector2d c(0.5 * k, 1.5);
    EXPECT_LT((first[j] - (at(k, 4) - 2.0 * c)).norm(), 1e-9) << k;
  }
}

TEST(MarkTracks, NewMarkMovesWithTheMedianOfItsThreeNearest) {
  // Mark 9 is only in the last frame; its three nearest shared marks move by
  // (1, 0), (2, 5), (7, 1) and a far one by (100, 100): it moves by (2, 1).
  const std::vector<Eigen::Vector2d> last_pts = {{10, 10}, {20, 10}, {10, 20}, {500, 500}, {12, 12}};
  const std::vector<int> last_labels = {1, 2, 3, 4, 9};
  const std::vector<Eigen::Vector2d> before_pts = {{9, 10}, {18, 5}, {3, 19}, {400, 400}};
  const std::vector<int> before_labels = {1, 2, 3, 4};
  const std::vector<Eigen::Vector2d> out =
      extrapolate_marks({last_pts, last_labels}, {before_pts, before_labels});
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[0], Eigen::Vector2d(11, 10));
  EXPECT_EQ(out[3], Eigen::Vector2d(600, 600));
  EXPECT_EQ(out[4], Eigen::Vector2d(14, 13));
  // With one neighbour it follows (10, 10) alone; five need five shared marks.
  const LabelledMarks last{last_pts, last_labels}, before{before_pts, before_labels};
  EXPECT_EQ(extrapolate_marks(last, before, nullptr, 1)[4], Eigen::Vector2d(13, 12));
  EXPECT_TRUE(extrapolate_marks(last, before, nullptr, 5).empty());
  EXPECT_THROW(extrapolate_marks(last, before, nullptr, 2), std::invalid_argument);  // no middle step
}

TEST(MarkTracks, TooFewSharedMarksGiveNothingAndBadListsThrow) {
  const Frame a = frame({0, 1, 2}, 0), b = frame({1, 2, 3}, 1);
  EXPECT_TRUE(extrapolate_marks({b.points, b.labels}, {a.points, a.labels}).empty());  // 2 shared
  const std::vector<int> short_labels = {1};
  EXPECT_THROW(extrapolate_marks({b.points, short_labels}, {a.points, a.labels}), std::invalid_argument);
}

}  // namespace
}  // namespace dome
