// Order statistics against numpy.quantile (numpy 1.24, the named methods),
// the independent reference for each convention.
#include "projection/core/statistics.h"

#include <gtest/gtest.h>

#include <random>

namespace dome {
namespace {

// numpy.quantile(v, q, method=m) for the two samples below, computed once:
//   python3 -c "import numpy as np; print(np.quantile([3.5,-1,7.25,2,2,10,0.5], 0.95, method='linear'))"
const std::vector<double> kOdd = {3.5, -1.0, 7.25, 2.0, 2.0, 10.0, 0.5};
const std::vector<double> kEven = {4.0, 1.0, 3.0, 2.0};

struct NumpyCase {
  double q;
  double odd_linear, odd_inverted_cdf, odd_higher;
  double even_linear, even_inverted_cdf, even_higher;
};
const NumpyCase kNumpy[] = {
    {0.0, -1.0, -1.0, -1.0, 1.0, 1.0, 1.0},
    {0.1, -0.09999999999999987, -1.0, 0.5, 1.3, 1.0, 2.0},
    {0.5, 2.0, 2.0, 2.0, 2.5, 2.0, 3.0},
    {0.95, 9.174999999999997, 10.0, 10.0, 3.8499999999999996, 4.0, 4.0},
    {1.0, 10.0, 10.0, 10.0, 4.0, 4.0, 4.0},
};

TEST(Statistics, QuantilesAgreeWithNumpysNamedMethods) {
  for (const NumpyCase& c : kNumpy) {
    EXPECT_NEAR(quantile(kOdd, c.q, QuantileMethod::kLinear), c.odd_linear, 1e-12) << c.q;
    EXPECT_EQ(quantile(kOdd, c.q, QuantileMethod::kInvertedCdf), c.odd_inverted_cdf) << c.q;
    EXPECT_EQ(quantile(kOdd, c.q, QuantileMethod::kHigher), c.odd_higher) << c.q;
    EXPECT_NEAR(quantile(kEven, c.q, QuantileMethod::kLinear), c.even_linear, 1e-12) << c.q;
    EXPECT_EQ(quantile(kEven, c.q, QuantileMethod::kInvertedCdf), c.even_inverted_cdf) << c.q;
    EXPECT_EQ(quantile(kEven, c.q, QuantileMethod::kHigher), c.even_higher) << c.q;
  }
}

TEST(Statistics, MedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  EXPECT_EQ(median(kEven), 2.5);
  EXPECT_EQ(median(kOdd), 2.0);
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(mean({1.0, 2.0, 6.0}), 3.0);
}

TEST(Statistics, PartialSelectionEqualsSortingOnManyRandomSamples) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(1 + trial % 37);
    for (double& x : v) x = u(rng);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const double q = (trial % 11) / 10.0;
    const double pos = q * static_cast<double>(v.size() - 1);
    const size_t i = static_cast<size_t>(pos);
    const double linear = i + 1 < v.size() ? sorted[i] + (pos - i) * (sorted[i + 1] - sorted[i]) : sorted[i];
    EXPECT_EQ(quantile(v, q, QuantileMethod::kLinear), linear);
    EXPECT_EQ(quantile(v, q, QuantileMethod::kHigher), sorted[static_cast<size_t>(std::ceil(pos))]);
  }
}

}  // namespace
}  // namespace dome
