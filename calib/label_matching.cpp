#include "calib/label_matching.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/calib3d.hpp>

#include "projection/core/error.h"
#include "projection/core/kd_tree.h"
#include "projection/core/statistics.h"

namespace dome {
namespace {

constexpr int kHomographyMarks = 4;     // point pairs cv::findHomography needs
constexpr int kCubicCoefficients = 10;  // of cubic_basis, per coordinate

}  // namespace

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
  if (max_rounds < 1) throw InputError("", 0, "max_rounds", "must be >= 1");
  if (local_neighbours < 1) throw InputError("", 0, "local_neighbours", "must be >= 1");
  if (!(registration_fraction > 0.0 && registration_fraction <= 1.0)) {
    throw InputError("", 0, "registration_fraction", "must lie in (0, 1]");
  }
  if (min_registration_marks < kHomographyMarks) {
    throw InputError("", 0, "min_registration_marks", "must be >= 4 (a homography needs 4 marks)");
  }
  if (!(std::isfinite(shift_radius_px) && shift_radius_px > 0.0)) {
    throw InputError("", 0, "shift_radius_px", "must be a positive number of pixels");
  }
  if (leftover_min_matches < kCubicCoefficients) {
    throw InputError("", 0, "leftover_min_matches", "must be >= 10 (the cubic warp has 10 coefficients)");
  }
  if (leftover_rounds < 1) throw InputError("", 0, "leftover_rounds", "must be >= 1");
}

namespace {

using Points = std::vector<Eigen::Vector2d>;

// The template's k-d tree and the gate of each template mark.
struct Template {
  const Points& points;
  PointIndex2d index;
  std::vector<double> gate;

  Template(const Points& p, const LabelMatchOptions& o) : points(p), index(p), gate(p.size(), o.gate_max_px) {
    if (p.size() < 2) return;
    for (size_t i = 0; i < p.size(); ++i) {
      size_t idx[2];
      double d2[2];
      index.nearest(p[i], 2, idx, d2);
      gate[i] = std::min(o.gate_max_px, o.gate_fraction * std::sqrt(d2[1]));
    }
  }
  // The nearest template mark to q, and its squared distance.
  size_t nearest(const Eigen::Vector2d& q, double* d2) const {
    size_t i = 0;
    index.nearest(q, 1, &i, d2);
    return i;
  }
  std::vector<int> nearest_of(const Points& pts) const {
    std::vector<int> out(pts.size());
    double d2 = 0;
    for (size_t j = 0; j < pts.size(); ++j) out[j] = static_cast<int>(nearest(pts[j], &d2));
    return out;
  }
};

Points transform_points(const cv::Matx33d& h, const Points& pts) {
  Points out(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const cv::Vec3d p = h * cv::Vec3d(pts[i].x(), pts[i].y(), 1.0);
    out[i] = {p[0] / p[2], p[1] / p[2]};
  }
  return out;
}

// Homography mapping src to dst (method 0: least squares; RANSAC with a
// threshold), or false if it cannot be fitted.
bool fit_homography(const Points& src, const Points& dst, int method, double threshold, cv::Matx33d* h) {
  if (src.size() < static_cast<size_t>(kHomographyMarks)) return false;
  std::vector<cv::Point2d> a, b;
  for (size_t i = 0; i < src.size(); ++i) {
    a.emplace_back(src[i].x(), src[i].y());
    b.emplace_back(dst[i].x(), dst[i].y());
  }
  const cv::Mat m = cv::findHomography(a, b, method, threshold);
  if (m.empty()) return false;
  *h = cv::Matx33d(m);
  return std::isfinite((*h)(2, 2)) && std::abs((*h)(2, 2)) > 1e-12;
}

// Step 1, Algorithm 4.2 lines 1-15: register `other` onto the template.
// Returns the registered copy T.
Points register_4_2(const Template& tm, const Points& other, const LabelMatchOptions& o, int method,
                    LabelMatch* out, cv::Matx33d* total = nullptr) {
  Points t = other;
  if (total) *total = cv::Matx33d::eye();
  const long n = static_cast<long>(other.size());
  if (tm.points.size() < static_cast<size_t>(kHomographyMarks) || n < kHomographyMarks) return t;
  long n_u = static_cast<long>(std::ceil(o.initial_unmatched_fraction * static_cast<double>(n)));
  long n_i = n;
  for (int it = 0; it < o.max_iterations && n_u > 0 && n_i > 0; ++it) {
    // Line 6, with at least the 4 points a homography needs (min_registration_marks).
    const long n_c = std::min(
        n, std::max(static_cast<long>(o.min_registration_marks),
                    static_cast<long>(std::ceil(o.registration_fraction * static_cast<double>(n - n_u)))));
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& p : t) centroid += p;
    centroid /= static_cast<double>(n);
    std::vector<size_t> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + n_c, order.end(), [&](size_t a, size_t b) {
      return (t[a] - centroid).squaredNorm() > (t[b] - centroid).squaredNorm();
    });
    Points src, dst;
    for (long k = 0; k < n_c; ++k) src.push_back(t[order[static_cast<size_t>(k)]]);
    for (int i : tm.nearest_of(src)) dst.push_back(tm.points[static_cast<size_t>(i)]);  // line 8
    cv::Matx33d h;
    ++out->iterations;
    // Line 9: the projective transform of the thesis, a least-squares fit (a
    // RANSAC fit to 8 points of a non-projective deformation keeps 4 and
    // extrapolates wildly into the centre).
    if (!fit_homography(src, dst, method, 0.0, &h)) break;
    t = transform_points(h, t);  // line 10
    if (total) *total = h * *total;
    std::vector<int> m = tm.nearest_of(t);  // line 11
    std::sort(m.begin(), m.end());
    const long unique = std::unique(m.begin(), m.end()) - m.begin();
    const long tmp = 2 * (n - unique);  // lines 12-14
    n_i = n_u - tmp;
    n_u = tmp;
  }
  return t;
}

// Step 0 (ours): the displacement shared by most marks, by voting. Every
// pair (template mark, other mark) proposes a translation; the one that puts
// the most marks of `other` within `radius` of a template mark wins. Between
// neighbouring frames the packed centre moves nearly rigidly (by up to
// 3 mark spacings), which this captures and nearest distance cannot.
Eigen::Vector2d dominant_shift(const Template& tm, const Points& other, double radius) {
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  int best_votes = -1;
  double best_spread = std::numeric_limits<double>::infinity();
  const double r2 = radius * radius;
  for (const Eigen::Vector2d& p : tm.points) {
    for (const Eigen::Vector2d& q : other) {
      const Eigen::Vector2d shift = p - q;
      int votes = 0;
      double spread = 0.0;
      for (const Eigen::Vector2d& o : other) {
        double d2 = 0;
        tm.nearest(o + shift, &d2);
        if (d2 <= r2) ++votes, spread += d2;
      }
      if (votes > best_votes || (votes == best_votes && spread < best_spread)) {
        best_votes = votes, best_spread = spread, best = shift;
      }
    }
  }
  return best;
}

// Mutual nearest matches inside the template's gate: for every mark of `t`
// its template index or -1.
std::vector<int> gated_mutual_nearest(const Template& tm, const Points& t) {
  const std::vector<int> near = tm.nearest_of(t);
  std::vector<int> best(tm.points.size(), -1);
  std::vector<double> best_d(tm.points.size(), std::numeric_limits<double>::infinity());
  for (size_t j = 0; j < t.size(); ++j) {
    const size_t i = static_cast<size_t>(near[j]);
    const double d = (t[j] - tm.points[i]).norm();
    if (d < best_d[i]) best_d[i] = d, best[i] = static_cast<int>(j);
  }
  std::vector<int> assign(t.size(), -1);
  for (size_t i = 0; i < tm.points.size(); ++i) {
    if (best[i] >= 0 && best_d[i] <= tm.gate[i]) assign[static_cast<size_t>(best[i])] = static_cast<int>(i);
  }
  return assign;
}

// Where each mark lies in the template: its first guess `hp` (registered by
// a homography, or a model's prediction) plus the median residual of its `k`
// nearest accepted neighbours (never itself: a wrong match cannot vouch for
// itself).
Points corrected(const Template& tm, const Points& hp, const std::vector<int>& assign, int k) {
  std::vector<size_t> acc;
  for (size_t j = 0; j < hp.size(); ++j) {
    if (assign[j] >= 0) acc.push_back(j);
  }
  Points out(hp.size());
  std::vector<std::pair<double, size_t>> by_dist;
  for (size_t j = 0; j < hp.size(); ++j) {
    by_dist.clear();
    for (size_t a : acc) {
      if (a != j) by_dist.emplace_back((hp[a] - hp[j]).squaredNorm(), a);
    }
    const size_t kk = std::min<size_t>(static_cast<size_t>(k), by_dist.size());
    std::partial_sort(by_dist.begin(), by_dist.begin() + static_cast<long>(kk), by_dist.end());
    // Component-wise median: robust to a wrong neighbour or two.
    std::vector<double> rx(kk), ry(kk);
    for (size_t q = 0; q < kk; ++q) {
      const size_t a = by_dist[q].second;
      const Eigen::Vector2d r = tm.points[static_cast<size_t>(assign[a])] - hp[a];
      rx[q] = r.x(), ry[q] = r.y();
    }
    out[j] = hp[j] + (kk > 0 ? Eigen::Vector2d(median(rx), median(ry)) : Eigen::Vector2d::Zero());
  }
  return out;
}

// The cubic polynomial basis of a point in normalised coordinates.
Eigen::Matrix<double, 1, kCubicCoefficients> cubic_basis(const Eigen::Vector2d& q) {
  const double x = q.x(), y = q.y();
  Eigen::Matrix<double, 1, kCubicCoefficients> b;
  b << 1, x, y, x * x, x * y, y * y, x * x * x, x * x * y, x * y * y, y * y * y;
  return b;
}

// Step 3: marks left unmatched on *both* sides by the gated growth. The
// homography cannot follow the radial, non-projective deformation of an EZ
// or LZ step at the periphery (it misplaces an isolated near mark there by
// more than its gate, 60+ px), and the local correction has no close
// neighbours to borrow from. A cubic polynomial warp fitted to all accepted
// matches follows it; the leftovers are then matched mutually nearest among
// the template marks still free, inside the same gates. Changes `assign`
// and, for newly accepted marks, `t`.
void match_leftovers(const Template& tm, const Points& other, const LabelMatchOptions& o,
                     std::vector<int>* assign, Points* t) {
  const size_t n = other.size();
  for (int round = 0; round < o.leftover_rounds; ++round) {
    std::vector<size_t> acc, left;
    std::vector<char> used(tm.points.size(), 0);
    for (size_t j = 0; j < n; ++j) {
      if ((*assign)[j] >= 0) {
        acc.push_back(j);
        used[static_cast<size_t>((*assign)[j])] = 1;
      } else {
        left.push_back(j);
      }
    }
    // Too few equations per coefficient and the fit extrapolates noise.
    if (left.empty() || acc.size() < static_cast<size_t>(o.leftover_min_matches) ||
        acc.size() == tm.points.size())
      return;
    Eigen::Vector2d lo = other[acc[0]], hi = other[acc[0]];
    for (size_t a : acc) lo = lo.cwiseMin(other[a]), hi = hi.cwiseMax(other[a]);
    const Eigen::Vector2d mid = 0.5 * (lo + hi);
    const double scale = std::max(1.0, 0.5 * (hi - lo).maxCoeff());
    auto norm = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d { return (p - mid) / scale; };
    Eigen::MatrixXd a(static_cast<Eigen::Index>(acc.size()), kCubicCoefficients);
    Eigen::MatrixXd b(static_cast<Eigen::Index>(acc.size()), 2);
    for (size_t k = 0; k < acc.size(); ++k) {
      a.row(static_cast<Eigen::Index>(k)) = cubic_basis(norm(other[acc[k]]));
      b.row(static_cast<Eigen::Index>(k)) = tm.points[static_cast<size_t>((*assign)[acc[k]])].transpose();
    }
    const Eigen::MatrixXd c = a.colPivHouseholderQr().solve(b);
    if (!c.allFinite()) return;
    auto warp = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
      return (cubic_basis(norm(p)) * c).transpose();
    };
    // Each leftover's position in the template: the warp plus the median
    // residual of its nearest accepted neighbours, as in step 2.
    Points warped(n);
    for (size_t j = 0; j < n; ++j) warped[j] = warp(other[j]);
    const Points pred = corrected(tm, warped, *assign, o.local_neighbours);
    // Mutual nearest between the leftovers and the free template marks.
    std::vector<int> best_other(tm.points.size(), -1);
    std::vector<double> best_d(tm.points.size(), std::numeric_limits<double>::infinity());
    std::vector<int> nearest_free(n, -1);
    for (size_t j : left) {
      double d_min = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < tm.points.size(); ++i) {
        if (used[i]) continue;
        const double d = (pred[j] - tm.points[i]).norm();
        if (d < d_min) d_min = d, nearest_free[j] = static_cast<int>(i);
      }
      const int i = nearest_free[j];
      if (i >= 0 && d_min < best_d[static_cast<size_t>(i)])
        best_d[static_cast<size_t>(i)] = d_min, best_other[static_cast<size_t>(i)] = static_cast<int>(j);
    }
    bool added = false;
    for (size_t i = 0; i < tm.points.size(); ++i) {
      const int j = best_other[i];
      if (j < 0 || nearest_free[static_cast<size_t>(j)] != static_cast<int>(i) || best_d[i] > tm.gate[i])
        continue;
      (*assign)[static_cast<size_t>(j)] = static_cast<int>(i);
      (*t)[static_cast<size_t>(j)] = pred[static_cast<size_t>(j)];
      added = true;
    }
    if (!added) return;
  }
}

// Step 2: gated growth from the registered positions `t`.
// With a `model` prediction (match_labels_predicted), the corrections are
// applied to the model's positions instead of a homography's: a model that
// is already accurate is only refined, never replaced by a projective fit
// that cannot follow an extreme step.
LabelMatch grow(const Template& tm, const Points& other, Points t, const LabelMatchOptions& o, LabelMatch out,
                const Points* model = nullptr) {
  const size_t n = other.size();
  std::vector<int> assign = gated_mutual_nearest(tm, t);
  cv::Matx33d h = cv::Matx33d::eye();
  for (int round = 0; round < o.max_rounds; ++round) {
    ++out.rounds;
    Points src, dst;
    for (size_t j = 0; j < n; ++j) {
      if (assign[j] < 0) continue;
      src.push_back(other[j]);
      dst.push_back(tm.points[static_cast<size_t>(assign[j])]);
    }
    if (model) {
      if (src.empty()) break;
      t = corrected(tm, *model, assign, o.local_neighbours);
    } else {
      if (!fit_homography(src, dst, cv::RANSAC, o.ransac_px, &h)) break;
      t = corrected(tm, transform_points(h, other), assign, o.local_neighbours);
    }
    std::vector<int> next = gated_mutual_nearest(tm, t);
    const bool stable = next == assign;
    assign = std::move(next);
    if (stable) break;
  }
  if (o.match_leftovers) match_leftovers(tm, other, o, &assign, &t);
  out.template_of = assign;
  out.template_from_other = h;
  double ss = 0.0;
  for (size_t j = 0; j < n; ++j) {
    if (assign[j] < 0) continue;
    ++out.matched;
    ss += (t[j] - tm.points[static_cast<size_t>(assign[j])]).squaredNorm();
  }
  out.unmatched = static_cast<int>(n) - out.matched;
  out.rms_px = out.matched > 0 ? std::sqrt(ss / out.matched) : 0.0;
  return out;
}

}  // namespace

std::vector<int> nearest_template(const Points& templ, const Points& other) {
  if (templ.empty()) return std::vector<int>(other.size(), -1);
  const Template tm(templ, LabelMatchOptions{});
  return tm.nearest_of(other);
}

LabelMatch match_labels(const Points& templ, const Points& other, const LabelMatchOptions& options) {
  options.validate();
  LabelMatch out;
  out.template_of.assign(other.size(), -1);
  out.unmatched = static_cast<int>(other.size());
  if (templ.empty() || other.empty()) return out;
  const Template tm(templ, options);
  // Three starts for the gated growth, the one that accepts most wins:
  // Algorithm 4.2's registration, no registration, and the dominant shift.
  LabelMatch best = grow(tm, other, register_4_2(tm, other, options, 0, &out), options, out);
  auto consider = [&](const Points& start) {
    const LabelMatch m = grow(tm, other, start, options, out);
    if (m.matched > best.matched || (m.matched == best.matched && m.rms_px < best.rms_px)) best = m;
  };
  LabelMatch robust = out;
  consider(register_4_2(tm, other, options, cv::LMEDS, &robust));
  consider(other);
  const Eigen::Vector2d shift = dominant_shift(tm, other, options.shift_radius_px);
  Points moved = other;
  for (auto& p : moved) p += shift;
  consider(moved);
  consider(register_4_2(tm, moved, options, 0, &robust));
  consider(register_4_2(tm, moved, options, cv::LMEDS, &robust));
  // Algorithm 4.2 the other way round, template onto other, inverted: when
  // marks enter at the periphery of `other` (a zoom out), they are exactly
  // the furthest marks and spoil the forward registration, but every
  // peripheral template mark still has its partner.
  if (other.size() >= static_cast<size_t>(kHomographyMarks) &&
      templ.size() >= static_cast<size_t>(kHomographyMarks)) {
    const Template to(other, options);
    for (const int method : {0, static_cast<int>(cv::LMEDS)}) {
      cv::Matx33d other_from_template;
      register_4_2(to, templ, options, method, &robust, &other_from_template);
      if (std::abs(cv::determinant(other_from_template)) > 1e-12) {
        consider(transform_points(other_from_template.inv(), other));
      }
    }
  }
  return best;
}

LabelMatch match_labels_predicted(const Points& templ, const Points& other, const Points& prediction,
                                  const LabelMatchOptions& options) {
  options.validate();
  if (prediction.size() != other.size()) {
    throw std::invalid_argument("match_labels_predicted: one prediction per mark of the other frame");
  }
  LabelMatch out;
  out.template_of.assign(other.size(), -1);
  out.unmatched = static_cast<int>(other.size());
  if (templ.empty() || other.empty()) return out;
  const Template tm(templ, options);
  return grow(tm, other, prediction, options, out, &prediction);
}

}  // namespace dome
