// The k-d tree's answers equal a brute-force search.
#include "projection/core/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace dome {
namespace {

TEST(PointIndex2d, NearestAndWithinEqualBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<Eigen::Vector2d> points(500);
  for (auto& p : points) p = {u(rng), u(rng)};
  const PointIndex2d index(points);
  EXPECT_EQ(index.size(), points.size());
  std::vector<std::pair<size_t, double>> hits;
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector2d query(u(rng), u(rng));
    std::vector<std::pair<double, size_t>> all;
    for (size_t i = 0; i < points.size(); ++i) all.emplace_back((points[i] - query).squaredNorm(), i);
    std::sort(all.begin(), all.end());
    size_t idx[5];
    double d2[5];
    ASSERT_EQ(index.nearest(query, 5, idx, d2), 5u);
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(idx[k], all[static_cast<size_t>(k)].second);
      EXPECT_DOUBLE_EQ(d2[k], all[static_cast<size_t>(k)].first);
    }
    index.within(query, 100.0, &hits);
    const size_t expected = static_cast<size_t>(
        std::count_if(all.begin(), all.end(), [](const auto& a) { return a.first <= 100.0; }));
    EXPECT_EQ(hits.size(), expected);
    for (const auto& [i, d] : hits) EXPECT_LE(d, 100.0);
  }
}

TEST(PointIndex2d, FewerPointsThanAskedGivesAll) {
  const std::vector<Eigen::Vector2d> points = {{0, 0}, {1, 0}};
  const PointIndex2d index(points);
  size_t idx[4];
  double d2[4];
  EXPECT_EQ(index.nearest({0.9, 0}, 4, idx, d2), 2u);
  EXPECT_EQ(idx[0], 1u);
}

}  // namespace
}  // namespace dome
