// Goshtasby's local weighted mean (calib/lwm.h).
#include "calib/lwm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace dome {
namespace {

std::vector<Eigen::Vector2d> grid(int n, double step) {
  std::vector<Eigen::Vector2d> p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.emplace_back(i * step, j * step);
  return p;
}

TEST(Lwm, ReproducesAQuadraticExactly) {
  // Every local fit is exact for a quadratic, so the weighted mean is too.
  const auto pts = grid(8, 0.1);
  auto f = [](const Eigen::Vector2d& q) {
    return Eigen::Vector2d(1 + 2 * q.x() - q.y() + 0.5 * q.x() * q.y(), 3 * q.x() * q.x() - q.y() * q.y());
  };
  std::vector<Eigen::Vector2d> vals;
  for (const auto& p : pts) vals.push_back(f(p));
  const LocalWeightedMean lwm(pts, vals, 12);
  for (const Eigen::Vector2d& q :
       {Eigen::Vector2d(0.33, 0.41), Eigen::Vector2d(0.05, 0.62), Eigen::Vector2d(0.7, 0.7)}) {
    const auto v = lwm.evaluate(q);
    ASSERT_TRUE(v);
    EXPECT_NEAR((*v - f(q)).norm(), 0.0, 1e-12);
  }
  EXPECT_FALSE(lwm.evaluate({5.0, 5.0}));  // outside every disc: no value
}

TEST(Lwm, SmoothFunctionToSecondOrder) {
  const auto pts = grid(15, 0.05);
  std::vector<Eigen::Vector2d> vals;
  for (const auto& p : pts) vals.emplace_back(std::sin(2 * p.x()) * std::cos(p.y()), std::exp(p.y()));
  const LocalWeightedMean lwm(pts, vals, 12);
  const Eigen::Vector2d q(0.312, 0.407);
  const Eigen::Vector2d truth(std::sin(2 * q.x()) * std::cos(q.y()), std::exp(q.y()));
  EXPECT_LT((*lwm.evaluate(q) - truth).norm(), 1e-4);  // cubic terms over a ~0.1 neighbourhood
}

TEST(Lwm, MovedLwmKeepsItsTree) {
  // The k-d tree points at the points it indexes: a moved LWM (as returned
  // or stored in a container) must still find them, and the moved-from one
  // must not be what it finds.
  const auto pts = grid(8, 0.1);
  std::vector<Eigen::Vector2d> vals;
  for (const auto& p : pts) vals.emplace_back(p.x() * p.y(), p.x() - p.y());
  auto lwm = std::make_unique<LocalWeightedMean>(pts, vals, 12);
  const Eigen::Vector2d q(0.33, 0.41);
  const Eigen::Vector2d before = *lwm->evaluate(q);
  LocalWeightedMean moved(std::move(*lwm));
  lwm.reset();
  EXPECT_EQ(*moved.evaluate(q), before);
  LocalWeightedMean assigned(grid(4, 1.0), std::vector<Eigen::Vector2d>(16, Eigen::Vector2d::Zero()), 12);
  assigned = std::move(moved);
  EXPECT_EQ(*assigned.evaluate(q), before);
}

TEST(Lwm, RejectsBadInput) {
  const auto pts = grid(3, 1.0);
  std::vector<Eigen::Vector2d> vals(pts.size(), Eigen::Vector2d::Zero());
  EXPECT_THROW(LocalWeightedMean(pts, vals, 12), std::invalid_argument);  // 9 < N
  EXPECT_THROW(LocalWeightedMean(pts, vals, 5), std::invalid_argument);   // N < 6
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2 * i);
  EXPECT_THROW(LocalWeightedMean(line, std::vector<Eigen::Vector2d>(20, Eigen::Vector2d::Zero()), 12),
               std::invalid_argument);
}

}  // namespace
}  // namespace dome
