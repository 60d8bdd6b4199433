#include "projection/core/statistics.h"

#include <algorithm>
#include <cmath>

namespace dome {

double quantile(std::vector<double> v, double q, QuantileMethod method) {
  if (v.empty()) return 0.0;
  const size_t n = v.size();
  auto at = [&v](size_t k) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
  };
  switch (method) {
    case QuantileMethod::kInvertedCdf: {
      const double rank = std::ceil(q * static_cast<double>(n));
      return at(std::min(n - 1, static_cast<size_t>(std::max(rank, 1.0)) - 1));
    }
    case QuantileMethod::kHigher:
      return at(std::min(n - 1, static_cast<size_t>(std::ceil(q * static_cast<double>(n - 1)))));
    case QuantileMethod::kLinear:
      break;
  }
  const double pos = q * static_cast<double>(n - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double lo = at(i);
  if (i + 1 >= n) return lo;
  // After nth_element everything past i is >= v[i]: the next order statistic is their minimum.
  const double hi = *std::min_element(v.begin() + static_cast<long>(i) + 1, v.end());
  return lo + (pos - static_cast<double>(i)) * (hi - lo);
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

}  // namespace dome
