#include "optimise/size_distance.h"

#include <cmath>
#include <functional>

#include "projection/core/csv.h"
#include "projection/core/error.h"
#include "projection/core/names.h"
#include "projection/ideal_lens.h"

namespace dome {
namespace {

const char* const kCornerNames[kBoxCorners] = {"FLT", "FLB", "FRT", "FRB", "RLT", "RLB", "RRT", "RRB"};

// y / f and x / f of a corner (eq. 4.9 solved for the coordinates).
double y_over_f(const AzimuthElevation& a) { return std::tan(a.elevation) / std::cos(a.azimuth); }
double x_over_f(const AzimuthElevation& a) { return std::tan(a.azimuth); }

// Root sum of squares of the change of `f` for an error `sigma` in each of
// the four angles of two corners (central differences).
double sensitivity(const std::function<double(const AzimuthElevation&, const AzimuthElevation&)>& f,
                   const AzimuthElevation& a, const AzimuthElevation& b, double sigma) {
  const double h = 1e-7;
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    AzimuthElevation ap = a, am = a, bp = b, bm = b;
    double* p = k == 0 ? &ap.azimuth : k == 1 ? &ap.elevation : k == 2 ? &bp.azimuth : &bp.elevation;
    double* m = k == 0 ? &am.azimuth : k == 1 ? &am.elevation : k == 2 ? &bm.azimuth : &bm.elevation;
    *p += h;
    *m -= h;
    const double derivative = (f(ap, bp) - f(am, bm)) / (2 * h);
    sum += derivative * derivative;
  }
  return std::sqrt(sum) * sigma;
}

bool both_seen(const BoxCorners& c, const BoxEdge& e) { return c.angles[e.a] && c.angles[e.b]; }

void require_some_edge(const BoxCorners& c) {
  for (const auto& e : box_edges()) {
    if (both_seen(c, e)) return;
  }
  throw InputError(
      "", 0, "corners",
      "no edge has both of its corners: give the angles of at least two corners that share an edge "
      "(e.g. FLT and FLB)");
}

void flag(EdgeEstimate* e, double value, const SizeOptions& o) {
  e->ill_conditioned = !(e->sensitivity_m <= o.max_relative_sensitivity * std::abs(value));
}

}  // namespace

const char* corner_name(int corner) { return kCornerNames[corner]; }

std::optional<int> corner_from_name(const std::string& name) {
  for (int i = 0; i < kBoxCorners; ++i) {
    if (name == kCornerNames[i]) return i;
  }
  return std::nullopt;
}

const char* edge_kind_name(EdgeKind kind) {
  static constexpr EnumNames<EdgeKind, 3> kKinds = {
      {{EdgeKind::kHeight, "height"}, {EdgeKind::kLength, "length"}, {EdgeKind::kWidth, "width"}}};
  return name_of(kKinds, kind);
}

const std::array<BoxEdge, 12>& box_edges() {
  static const std::array<BoxEdge, 12> edges = {{
      {"FL*", EdgeKind::kHeight, kFLT, kFLB, false},  // eq. 4.10a
      {"FR*", EdgeKind::kHeight, kFRT, kFRB, false},  // eq. 4.10b
      {"RL*", EdgeKind::kHeight, kRLT, kRLB, true},   // eq. 4.10c (at d + l)
      {"RR*", EdgeKind::kHeight, kRRT, kRRB, true},   // eq. 4.10d (at d + l)
      {"*LT", EdgeKind::kLength, kFLT, kRLT, false},  // eq. 4.11a
      {"*RT", EdgeKind::kLength, kFRT, kRRT, false},  // eq. 4.11b
      {"*LB", EdgeKind::kLength, kFLB, kRLB, false},  // eq. 4.11c
      {"*RB", EdgeKind::kLength, kFRB, kRRB, false},  // eq. 4.11d
      {"F*T", EdgeKind::kWidth, kFLT, kFRT, false},   // eq. 4.12a
      {"F*B", EdgeKind::kWidth, kFLB, kFRB, false},   // eq. 4.12b
      {"R*T", EdgeKind::kWidth, kRLT, kRRT, true},    // eq. 4.12c
      {"R*B", EdgeKind::kWidth, kRLB, kRRB, true},    // eq. 4.12d
  }};
  return edges;
}

double height_from_angles(double f, const AzimuthElevation& top, const AzimuthElevation& bottom) {
  return f * (y_over_f(top) - y_over_f(bottom));  // eq. 4.10
}

double length_from_angles(double d, const AzimuthElevation& front, const AzimuthElevation& rear) {
  // eq. 4.11: front and rear corner share y, so d y_F' = (d + l) y_R'.
  return d * (y_over_f(front) / y_over_f(rear) - 1.0);
}

double width_from_angles(double f, const AzimuthElevation& left, const AzimuthElevation& right) {
  return f * (x_over_f(right) - x_over_f(left));  // eq. 4.12
}

double distance_from_height(double h, const AzimuthElevation& top, const AzimuthElevation& bottom) {
  return h / (y_over_f(top) - y_over_f(bottom));
}

double front_distance_from_length(double l, const AzimuthElevation& front, const AzimuthElevation& rear) {
  return l / (y_over_f(front) / y_over_f(rear) - 1.0);
}

double distance_from_width(double w, const AzimuthElevation& left, const AzimuthElevation& right) {
  return w / (x_over_f(right) - x_over_f(left));
}

void SizeOptions::validate() const {
  if (!(angle_sigma_rad > 0) || !std::isfinite(angle_sigma_rad)) {
    throw InputError("", 0, "angle_sigma_rad", "must be a positive angle in rad");
  }
  if (!(max_relative_sensitivity > 0) || !std::isfinite(max_relative_sensitivity)) {
    throw InputError("", 0, "max_relative_sensitivity", "must be a positive fraction");
  }
}

std::vector<EdgeEstimate> estimate_sizes(const BoxCorners& c, double d, const SizeOptions& o) {
  o.validate();
  require_some_edge(c);
  std::vector<EdgeEstimate> out;
  // Lengths first: the rear face's distance needs them.
  double sum_good = 0.0, sum_all = 0.0, var_good = 0.0, var_all = 0.0;
  int n_good = 0, n_all = 0;
  for (const auto& e : box_edges()) {
    if (e.kind != EdgeKind::kLength || !both_seen(c, e)) continue;
    const auto f = [d](const AzimuthElevation& a, const AzimuthElevation& b) {
      return length_from_angles(d, a, b);
    };
    EdgeEstimate est{e.name, e.kind, false, f(*c.angles[e.a], *c.angles[e.b]), d, 0.0, false};
    est.sensitivity_m = sensitivity(f, *c.angles[e.a], *c.angles[e.b], o.angle_sigma_rad);
    flag(&est, est.length_m, o);
    sum_all += est.length_m;
    var_all += est.sensitivity_m * est.sensitivity_m;
    ++n_all;
    if (!est.ill_conditioned) {
      sum_good += est.length_m;
      var_good += est.sensitivity_m * est.sensitivity_m;
      ++n_good;
    }
    out.push_back(est);
  }
  const bool have_rear = n_all > 0;
  const double l = n_good > 0 ? sum_good / n_good : (n_all > 0 ? sum_all / n_all : 0.0);
  // Standard error of a mean of n estimates with the given variances.
  const double l_sigma =
      n_good > 0 ? std::sqrt(var_good) / n_good : (n_all > 0 ? std::sqrt(var_all) / n_all : 0.0);

  std::vector<EdgeEstimate> faces;
  for (const auto& e : box_edges()) {
    if (e.kind == EdgeKind::kLength || !both_seen(c, e)) continue;
    if (e.rear_face && !have_rear) continue;
    const double f_dist = e.rear_face ? d + l : d;
    std::function<double(const AzimuthElevation&, const AzimuthElevation&)> f;
    if (e.kind == EdgeKind::kHeight) {
      f = [f_dist](const AzimuthElevation& a, const AzimuthElevation& b) {
        return height_from_angles(f_dist, a, b);
      };
    } else {
      f = [f_dist](const AzimuthElevation& a, const AzimuthElevation& b) {
        return width_from_angles(f_dist, a, b);
      };
    }
    EdgeEstimate est{e.name, e.kind, e.rear_face, f(*c.angles[e.a], *c.angles[e.b]), f_dist, 0.0, false};
    est.sensitivity_m = sensitivity(f, *c.angles[e.a], *c.angles[e.b], o.angle_sigma_rad);
    if (e.rear_face) {
      // The rear face's distance carries the length estimate's error.
      const double through_l = est.length_m / f_dist * l_sigma;
      est.sensitivity_m = std::hypot(est.sensitivity_m, through_l);
    }
    flag(&est, est.length_m, o);
    faces.push_back(est);
  }
  // Table order: heights, lengths, widths.
  std::vector<EdgeEstimate> ordered;
  for (const EdgeKind k : {EdgeKind::kHeight, EdgeKind::kLength, EdgeKind::kWidth}) {
    for (const auto* list : {&faces, &out}) {
      for (const auto& e : *list) {
        if (e.kind == k) ordered.push_back(e);
      }
    }
  }
  return ordered;
}

std::vector<EdgeEstimate> estimate_distances(const BoxCorners& c, double w, double h, double l,
                                             const SizeOptions& o) {
  o.validate();
  require_some_edge(c);
  std::vector<EdgeEstimate> out;
  for (const auto& e : box_edges()) {
    if (!both_seen(c, e)) continue;
    std::function<double(const AzimuthElevation&, const AzimuthElevation&)> f;
    double length = 0.0;
    switch (e.kind) {
      case EdgeKind::kHeight:
        length = h;
        f = [h](const AzimuthElevation& a, const AzimuthElevation& b) {
          return distance_from_height(h, a, b);
        };
        break;
      case EdgeKind::kLength:
        length = l;
        f = [l](const AzimuthElevation& a, const AzimuthElevation& b) {
          return front_distance_from_length(l, a, b);
        };
        break;
      case EdgeKind::kWidth:
        length = w;
        f = [w](const AzimuthElevation& a, const AzimuthElevation& b) {
          return distance_from_width(w, a, b);
        };
        break;
    }
    EdgeEstimate est{e.name, e.kind, e.rear_face, length, f(*c.angles[e.a], *c.angles[e.b]), 0.0, false};
    est.sensitivity_m = sensitivity(f, *c.angles[e.a], *c.angles[e.b], o.angle_sigma_rad);
    flag(&est, est.distance_m, o);
    out.push_back(est);
  }
  return out;
}

BoxCorners read_corner_csv(const std::string& path) {
  const CsvFile csv = CsvFile::read(path);
  csv.require_header({"corner", "azimuth_deg", "elevation_deg"});
  BoxCorners corners;
  std::array<int, kBoxCorners> line_of{};
  for (const auto& r : csv.records()) {
    const std::string name = csv.text(r, 0);
    const auto corner = corner_from_name(name);
    if (!corner) {
      throw InputError(path, r.line, "corner",
                       "unknown corner '" + name + "': expected one of FLT FLB FRT FRB RLT RLB RRT RRB");
    }
    if (corners.angles[*corner]) {
      throw InputError(
          path, r.line, "corner",
          "corner " + name + " given twice (first on line " + std::to_string(line_of[*corner]) + ")");
    }
    const double az = csv.number(r, 1), el = csv.number(r, 2);
    if (!(std::abs(az) < 90.0)) {
      throw InputError(path, r.line, "azimuth_deg",
                       "corner " + name + " at azimuth " + csv.text(r, 1) +
                           " deg cannot be seen ahead of the observer: need |azimuth| < 90");
    }
    if (!(std::abs(el) < 90.0)) {
      throw InputError(path, r.line, "elevation_deg",
                       "corner " + name + " at elevation " + csv.text(r, 2) +
                           " deg cannot be seen: need |elevation| < 90");
    }
    corners.angles[*corner] = AzimuthElevation{az * kPi / 180.0, el * kPi / 180.0};
    line_of[*corner] = r.line;
  }
  return corners;
}

}  // namespace dome
