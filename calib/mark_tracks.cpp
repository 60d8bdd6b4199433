#include "calib/mark_tracks.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace dome {

namespace {

std::map<int, size_t> index_of(const LabelledMarks& m) {
  if (m.points.size() != m.labels.size())
    throw std::invalid_argument("extrapolate_marks: one label per mark");
  std::map<int, size_t> out;
  for (size_t k = 0; k < m.labels.size(); ++k) out[m.labels[k]] = k;
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> extrapolate_marks(const LabelledMarks& last, const LabelledMarks& before,
                                               const LabelledMarks* before_that, int neighbours) {
  if (last.points.size() != last.labels.size())
    throw std::invalid_argument("extrapolate_marks: one label per mark");
  if (neighbours < 1 || neighbours % 2 == 0)
    throw std::invalid_argument("extrapolate_marks: neighbours must be odd and positive");
  const std::map<int, size_t> in_before = index_of(before);
  const std::map<int, size_t> in_before_that = before_that ? index_of(*before_that) : std::map<int, size_t>{};
  const size_t n = last.points.size();
  std::vector<Eigen::Vector2d> step(n, Eigen::Vector2d::Zero());
  std::vector<char> known(n, 0);
  std::vector<size_t> known_list;
  for (size_t j = 0; j < n; ++j) {
    const auto b = in_before.find(last.labels[j]);
    if (b == in_before.end()) continue;
    step[j] = last.points[j] - before.points[b->second];
    const auto bb = in_before_that.find(last.labels[j]);
    // Second order: the next step differs from the last as the last did
    // from the one before.
    if (bb != in_before_that.end())
      step[j] += step[j] - (before.points[b->second] - before_that->points[bb->second]);
    known[j] = 1;
    known_list.push_back(j);
  }
  const size_t k_near = static_cast<size_t>(neighbours);
  if (known_list.size() < k_near) return {};
  std::vector<std::pair<double, size_t>> by_dist;
  std::vector<double> sx(k_near), sy(k_near);
  for (size_t j = 0; j < n; ++j) {
    if (known[j]) continue;
    by_dist.clear();
    for (size_t k : known_list) by_dist.emplace_back((last.points[k] - last.points[j]).squaredNorm(), k);
    std::partial_sort(by_dist.begin(), by_dist.begin() + static_cast<long>(k_near), by_dist.end());
    for (size_t q = 0; q < k_near; ++q)
      sx[q] = step[by_dist[q].second].x(), sy[q] = step[by_dist[q].second].y();
    std::sort(sx.begin(), sx.end());
    std::sort(sy.begin(), sy.end());
    step[j] = {sx[k_near / 2], sy[k_near / 2]};
  }
  std::vector<Eigen::Vector2d> out(n);
  for (size_t j = 0; j < n; ++j) out[j] = last.points[j] + step[j];
  return out;
}

}  // namespace dome
