#pragma once
// Order statistics with the convention named, so that two figures called
// "p95" in this project are always computed the same way. The names are
// numpy.quantile's `method`s (numpy 1.22+), which tests check against.
//
//   kLinear        numpy's default: interpolates between the two order
//                  statistics around q (n - 1); the median of an even count
//                  is the mean of the middle two.
//   kInvertedCdf   the smallest value with at least q n values at or below
//                  it (nearest rank): always a value that occurred.
//   kHigher        the order statistic at ceil(q (n - 1)): the upper median
//                  at q = 0.5, a value that occurred, cheap (one nth_element).

#include <vector>

namespace dome {

enum class QuantileMethod { kLinear, kInvertedCdf, kHigher };

// q in [0, 1]; 0 for no values. Takes the values by copy (it reorders them).
double quantile(std::vector<double> values, double q, QuantileMethod method = QuantileMethod::kLinear);
inline double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

double mean(const std::vector<double>& values);  // 0 for no values

}  // namespace dome
