#include "calib/label_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>
#include <opencv2/calib3d.hpp>

#include "projection/error.h"

namespace dome {

void LabelMatchOptions::validate() const {
  if (!(initial_unmatched_fraction > 0.0 && initial_unmatched_fraction < 1.0)) {
    throw InputError("", 0, "initial_unmatched_fraction", "must lie in (0, 1)");
  }
  if (max_iterations < 1) throw InputError("", 0, "max_iterations", "must be >= 1");
  if (!(ransac_px > 0.0)) throw InputError("", 0, "ransac_px", "must be > 0");
  if (!(gate_fraction > 0.0 && gate_fraction <= 0.5)) {
    throw InputError("", 0, "gate_fraction", "must lie in (0, 0.5] (beyond 0.5 two marks could claim one)");
  }
  if (!(gate_max_px > 0.0)) throw InputError("", 0, "gate_max_px", "must be > 0");
  if (refine_rounds < 0) throw InputError("", 0, "refine_rounds", "must be >= 0");
  if (local_rounds < 0 || local_neighbours < 1) throw InputError("", 0, "local_rounds", "must be >= 0 (neighbours >= 1)");
}

namespace {

using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Tree = nanoflann::KDTreeEigenMatrixAdaptor<PointMatrix, 2>;

PointMatrix to_matrix(const std::vector<Eigen::Vector2d>& pts) {
  PointMatrix m(static_cast<Eigen::Index>(pts.size()), 2);
  for (size_t i = 0; i < pts.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return m;
}

// k nearest (k = 1 or 2) in the tree: indices and distances.
void knn(const Tree& tree, const Eigen::Vector2d& q, size_t k, Eigen::Index* idx, double* d2) {
  const double query[2] = {q.x(), q.y()};
  tree.query(query, k, idx, d2);
}

std::vector<Eigen::Vector2d> transform_points(const cv::Matx33d& h, const std::vector<Eigen::Vector2d>& pts) {
  std::vector<Eigen::Vector2d> out(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const cv::Vec3d p = h * cv::Vec3d(pts[i].x(), pts[i].y(), 1.0);
    out[i] = {p[0] / p[2], p[1] / p[2]};
  }
  return out;
}

// Homography mapping src to dst, or nothing if it cannot be fitted.
bool fit_homography(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst, double ransac,
                    cv::Matx33d* h) {
  if (src.size() < 4) return false;
  std::vector<cv::Point2d> a, b;
  for (size_t i = 0; i < src.size(); ++i) {
    a.emplace_back(src[i].x(), src[i].y());
    b.emplace_back(dst[i].x(), dst[i].y());
  }
  const cv::Mat m = cv::findHomography(a, b, ransac > 0 ? cv::RANSAC : 0, ransac > 0 ? ransac : 3.0);
  if (m.empty()) return false;
  *h = cv::Matx33d(m);
  return std::isfinite((*h)(2, 2)) && std::abs((*h)(2, 2)) > 1e-12;
}

}  // namespace

std::vector<int> nearest_template(const std::vector<Eigen::Vector2d>& templ,
                                  const std::vector<Eigen::Vector2d>& other) {
  std::vector<int> out(other.size(), -1);
  if (templ.empty()) return out;
  const PointMatrix m = to_matrix(templ);
  const Tree tree(2, std::cref(m), 10);
  for (size_t j = 0; j < other.size(); ++j) {
    Eigen::Index i = 0;
    double d2 = 0;
    knn(tree, other[j], 1, &i, &d2);
    out[j] = static_cast<int>(i);
  }
  return out;
}

LabelMatch match_labels(const std::vector<Eigen::Vector2d>& templ, const std::vector<Eigen::Vector2d>& other,
                        const LabelMatchOptions& options) {
  options.validate();
  LabelMatch out;
  const size_t n = other.size();
  out.template_of.assign(n, -1);
  if (templ.empty() || n == 0) {
    out.unmatched = static_cast<int>(n);
    return out;
  }
  const PointMatrix tm = to_matrix(templ);
  const Tree tree(2, std::cref(tm), 10);

  // The acceptance gate of each template mark: a fraction of the distance to
  // its nearest neighbour in the template.
  std::vector<double> gate(templ.size(), options.gate_max_px);
  if (templ.size() >= 2) {
    for (size_t i = 0; i < templ.size(); ++i) {
      Eigen::Index idx[2];
      double d2[2];
      knn(tree, templ[i], 2, idx, d2);
      gate[i] = std::min(options.gate_max_px, options.gate_fraction * std::sqrt(d2[1]));
    }
  }

  // Algorithm 4.2: register `t` (a copy of other) onto the template.
  std::vector<Eigen::Vector2d> t = other;
  cv::Matx33d total = cv::Matx33d::eye();
  if (templ.size() >= 4 && n >= 4) {
    const long nn = static_cast<long>(n);
    long n_u = static_cast<long>(std::ceil(options.initial_unmatched_fraction * nn));
    long n_i = nn;
    for (int it = 0; it < options.max_iterations && n_u > 0 && n_i > 0; ++it) {
      const long n_c = std::min(nn, std::max(4L, static_cast<long>(std::ceil(0.5 * (nn - n_u)))));
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      for (const auto& p : t) centroid += p;
      centroid /= static_cast<double>(n);
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + n_c, order.end(), [&](size_t a, size_t b) {
        return (t[a] - centroid).squaredNorm() > (t[b] - centroid).squaredNorm();
      });
      std::vector<Eigen::Vector2d> src, dst;
      for (long k = 0; k < n_c; ++k) src.push_back(t[order[static_cast<size_t>(k)]]);
      const std::vector<int> m = nearest_template(templ, src);
      for (int i : m) dst.push_back(templ[static_cast<size_t>(i)]);
      cv::Matx33d h;
      ++out.iterations;
      if (!fit_homography(src, dst, options.ransac_px, &h)) break;
      t = transform_points(h, t);
      total = h * total;
      const std::vector<int> all = nearest_template(templ, t);
      std::vector<int> uniq = all;
      std::sort(uniq.begin(), uniq.end());
      const long unique = std::unique(uniq.begin(), uniq.end()) - uniq.begin();
      const long tmp = 2 * (nn - unique);  // lines 12-14
      n_i = n_u - tmp;
      n_u = tmp;
    }
  }

  // Two starts for the acceptance rounds: Algorithm 4.2's registration, and
  // no registration at all (small steps), whichever accepts more matches.
  const std::vector<Eigen::Vector2d> registered = t;
  LabelMatch best_out;
  for (int start = 0; start < 2; ++start) {
  t = start == 0 ? registered : other;
  if (start == 1) total = cv::Matx33d::eye();
  // Accept mutual nearest matches inside the gate; refit on all of them;
  // then correct each mark by the mean residual of its accepted neighbours
  // (the deformation between frames is smooth but not projective).
  std::vector<int> assign(n, -1);
  const int rounds = options.refine_rounds + options.local_rounds;
  for (int round = 0; round <= rounds; ++round) {
    std::vector<int> near = nearest_template(templ, t);
    std::vector<int> best(templ.size(), -1);
    std::vector<double> best_d(templ.size(), std::numeric_limits<double>::infinity());
    for (size_t j = 0; j < n; ++j) {
      const size_t i = static_cast<size_t>(near[j]);
      const double d = (t[j] - templ[i]).norm();
      if (d < best_d[i]) {
        best_d[i] = d;
        best[i] = static_cast<int>(j);
      }
    }
    std::fill(assign.begin(), assign.end(), -1);
    std::vector<Eigen::Vector2d> src, dst;
    for (size_t i = 0; i < templ.size(); ++i) {
      if (best[i] < 0 || best_d[i] > gate[i]) continue;
      assign[static_cast<size_t>(best[i])] = static_cast<int>(i);
      src.push_back(other[static_cast<size_t>(best[i])]);
      dst.push_back(templ[i]);
    }
    if (round == rounds) break;
    if (round < options.refine_rounds) {
      cv::Matx33d h;
      if (!fit_homography(src, dst, options.ransac_px, &h)) break;
      total = h;
      t = transform_points(h, other);
      continue;
    }
    // Local correction from the k nearest accepted neighbours (not itself).
    std::vector<size_t> acc;
    for (size_t j = 0; j < n; ++j) {
      if (assign[j] >= 0) acc.push_back(j);
    }
    if (acc.size() < 4) break;
    std::vector<Eigen::Vector2d> moved(n);
    std::vector<std::pair<double, size_t>> by_dist;
    for (size_t j = 0; j < n; ++j) {
      by_dist.clear();
      for (size_t a : acc) {
        if (a != j) by_dist.emplace_back((t[a] - t[j]).squaredNorm(), a);
      }
      const size_t k = std::min<size_t>(static_cast<size_t>(options.local_neighbours), by_dist.size());
      std::partial_sort(by_dist.begin(), by_dist.begin() + static_cast<long>(k), by_dist.end());
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (size_t q = 0; q < k; ++q) {
        const size_t a = by_dist[q].second;
        mean += templ[static_cast<size_t>(assign[a])] - t[a];
      }
      moved[j] = t[j] + (k > 0 ? Eigen::Vector2d(mean / static_cast<double>(k)) : Eigen::Vector2d::Zero());
    }
    t = moved;
  }
  LabelMatch cand = out;
  cand.template_of = assign;
  cand.template_from_other = total;
  double ss = 0.0;
  for (size_t j = 0; j < n; ++j) {
    if (assign[j] < 0) continue;
    ++cand.matched;
    ss += (t[j] - templ[static_cast<size_t>(assign[j])]).squaredNorm();
  }
  cand.unmatched = static_cast<int>(n) - cand.matched;
  cand.rms_px = cand.matched > 0 ? std::sqrt(ss / cand.matched) : 0.0;
  if (start == 0 || cand.matched > best_out.matched ||
      (cand.matched == best_out.matched && cand.rms_px < best_out.rms_px)) {
    best_out = cand;
  }
  }
  return best_out;
}

}  // namespace dome
