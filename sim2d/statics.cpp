#include "sim2d/statics.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "projection/core/error.h"
#include "projection/core/units.h"

namespace dome::sim {
namespace {

// Root of f on [a, b] by bisection (f(a), f(b) of opposite signs), to machine
// precision: these figures are quoted to four digits.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// First sign change of f on a fine grid over [a, b], refined; NaN if none.
double first_root(const std::function<double(double)>& f, double a, double b) {
  const int n = 2000;
  double x0 = a, f0 = f(a);
  for (int i = 1; i <= n; ++i) {
    const double x1 = a + (b - a) * i / n, f1 = f(x1);
    if (f0 == 0) return x0;
    if ((f0 > 0) != (f1 > 0)) return bisect(f, x0, x1);
    x0 = x1;
    f0 = f1;
  }
  return std::nan("");
}

double kerb_max_m(const StaticsInput& s) { return 2 * s.rear_radius_m; }

}  // namespace

StaticsInput statics_input(const ChairParams& p) {
  StaticsInput s;
  s.weight_n = p.statics_mass_kg * p.gravity_m_s2;
  s.d_m = p.com_x_m;
  s.h_m = p.com_height_m;
  s.rear_radius_m = p.drive_wheel_radius_m;
  s.front_radius_m = p.castor_wheel_radius_m;
  s.front_x_m = p.castor_x_m;
  s.front_drop_m = p.castor_drop_m;
  s.torque_nm = p.motor_torque_nm;
  return s;
}

double incline_torque_min(const StaticsInput& s, double a) {
  return s.weight_n * s.rear_radius_m * std::sin(a);
}

double incline_torque_max(const StaticsInput& s, double a) {
  return s.weight_n * (s.d_m * std::cos(a) - s.h_m * std::sin(a));
}

double kerb_angle(const StaticsInput& s, double kerb) {
  const double l = std::hypot(s.front_x_m, s.front_drop_m);
  return std::asin((s.rear_radius_m - s.front_radius_m) / l) +
         std::asin((kerb + s.front_radius_m - s.rear_radius_m) / l);  // eq. 3.15
}

double kerb_torque_min(const StaticsInput& s, double kerb) {
  const double a = kerb_angle(s, kerb);
  const double front_share = (s.d_m * std::cos(a) - s.h_m * std::sin(a)) /
                             (s.front_x_m * std::cos(a) + s.front_drop_m * std::sin(a));  // eq. 3.20b
  const double w_rear = s.weight_n * (1 - front_share);                                   // eq. 3.20a
  const double arm =
      std::sqrt(std::max(0.0, s.rear_radius_m * s.rear_radius_m -
                                  (kerb - s.rear_radius_m) * (kerb - s.rear_radius_m)));  // eq. 3.22
  return w_rear * arm;                                                                    // eq. 3.21
}

double kerb_torque_max(const StaticsInput& s, double kerb) {
  return incline_torque_max(s, kerb_angle(s, kerb));
}

void StaticsInput::validate() const {
  const StaticsInput& s = *this;
  auto bad = [](const char* field, const std::string& m) { throw InputError("", 0, field, m); };
  if (!(s.weight_n > 0)) bad("weight_n", "the weight must be positive");
  if (!(s.d_m > 0 && s.d_m < s.front_x_m)) bad("d_m", "the centre of mass must lie between the axles");
  if (!(s.h_m >= 0)) bad("h_m", "the centre of mass height must not be negative");
  if (!(s.torque_nm > 0)) bad("torque_nm", "the motor torque must be positive");
  if (!(s.rear_radius_m > 0 && s.front_radius_m > 0 && s.front_x_m > 0))
    bad("chair", "wheel sizes must be positive");
}

StaticsResult solve_statics(const StaticsInput& s) {
  s.validate();
  StaticsResult r;
  // Incline: tau_min = tau_max at tan a = d / (r + h) (eqs. 3.10, 3.13).
  const double a_ceiling = std::atan2(s.d_m, s.rear_radius_m + s.h_m);
  r.incline_ceiling_deg = a_ceiling / kDeg;
  r.incline_ceiling_torque_nm = incline_torque_min(s, a_ceiling);
  // With torque T: T >= tau_min(a) and T <= tau_max(a); both bounds fall
  // with... tau_min rises, tau_max falls with a.
  const double a_tip =
      first_root([&](double a) { return incline_torque_max(s, a) - s.torque_nm; }, 0, M_PI / 2);
  const double a_weak = s.torque_nm >= s.weight_n * s.rear_radius_m
                            ? M_PI / 2
                            : std::asin(s.torque_nm / (s.weight_n * s.rear_radius_m));
  const double a_max =
      std::isnan(a_tip) ? (incline_torque_max(s, 0) < s.torque_nm ? 0 : a_weak) : std::min(a_tip, a_weak);
  r.max_incline_deg = a_max / kDeg;
  // Kerb: the heights for which eq. 3.15 is defined run from r - r_F - |d_RF|
  // (clipped at 0) to 2 r.
  const double lo =
      std::max(0.0, s.rear_radius_m - s.front_radius_m - std::hypot(s.front_x_m, s.front_drop_m)) + 1e-9;
  const double hi =
      std::min(kerb_max_m(s), s.rear_radius_m - s.front_radius_m + std::hypot(s.front_x_m, s.front_drop_m)) -
      1e-9;
  const double k_ceiling =
      first_root([&](double k) { return kerb_torque_min(s, k) - kerb_torque_max(s, k); }, lo, hi);
  r.kerb_ceiling_cm = 100 * k_ceiling;
  r.kerb_ceiling_torque_nm = std::isnan(k_ceiling) ? std::nan("") : kerb_torque_min(s, k_ceiling);
  const double k_weak = first_root([&](double k) { return kerb_torque_min(s, k) - s.torque_nm; }, lo, hi);
  const double k_tip = first_root([&](double k) { return kerb_torque_max(s, k) - s.torque_nm; }, lo, hi);
  double k_max = std::isnan(k_weak) ? hi : k_weak;
  if (!std::isnan(k_tip)) k_max = std::min(k_max, k_tip);
  if (kerb_torque_max(s, lo) < s.torque_nm) k_max = 0;  // tips over at once
  r.max_kerb_cm = 100 * k_max;
  // Fig. 3.10: the d at which tau_min = tau_max for a 10 cm kerb.
  StaticsInput t = s;
  const double d10 = first_root(
      [&](double d) {
        t.d_m = d;
        return kerb_torque_min(t, 0.10) - kerb_torque_max(t, 0.10);
      },
      1e-4, s.front_x_m - 1e-4);
  r.kerb10_min_d_cm = 100 * d10;
  return r;
}

nlohmann::json to_json(const StaticsResult& r) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  return {{"incline_ceiling_deg", num(r.incline_ceiling_deg)},
          {"incline_ceiling_torque_nm", num(r.incline_ceiling_torque_nm)},
          {"max_incline_deg", num(r.max_incline_deg)},
          {"kerb_ceiling_cm", num(r.kerb_ceiling_cm)},
          {"kerb_ceiling_torque_nm", num(r.kerb_ceiling_torque_nm)},
          {"max_kerb_cm", num(r.max_kerb_cm)},
          {"kerb10_min_d_cm", num(r.kerb10_min_d_cm)}};
}

std::string stated(double value, int decimals, StatedSide side) {
  if (!std::isfinite(value)) return "";
  const double scale = std::pow(10.0, decimals);
  // A tolerance of 1e-9 of a last digit keeps values that are exactly on a
  // digit (up to floating-point noise) from moving by one.
  const double x = value * scale;
  double q = std::nearbyint(x);
  if (side == StatedSide::kDown && std::abs(x - q) > 1e-9) q = std::floor(x);
  if (side == StatedSide::kUp && std::abs(x - q) > 1e-9) q = std::ceil(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, q / scale);
  return buf;
}

nlohmann::json stated_results(const StaticsResult& r) {
  auto s = [](double v, int decimals, StatedSide side) {
    return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(stated(v, decimals, side));
  };
  return {{"incline_ceiling_deg", s(r.incline_ceiling_deg, 2, StatedSide::kDown)},
          {"incline_ceiling_torque_nm", s(r.incline_ceiling_torque_nm, 2, StatedSide::kNearest)},
          {"max_incline_deg", s(r.max_incline_deg, 2, StatedSide::kDown)},
          {"kerb_ceiling_cm", s(r.kerb_ceiling_cm, 2, StatedSide::kDown)},
          {"kerb_ceiling_torque_nm", s(r.kerb_ceiling_torque_nm, 2, StatedSide::kNearest)},
          {"max_kerb_cm", s(r.max_kerb_cm, 1, StatedSide::kDown)},
          {"kerb10_min_d_cm", s(r.kerb10_min_d_cm, 2, StatedSide::kUp)}};
}

nlohmann::json statics_curves(const StaticsInput& s) {
  nlohmann::json j;
  {
    std::vector<double> a, lo, hi;
    for (int i = 0; i <= 300; ++i) {
      const double deg = 30.0 * i / 300;
      a.push_back(deg);
      lo.push_back(incline_torque_min(s, deg * kDeg));
      hi.push_back(incline_torque_max(s, deg * kDeg));
    }
    j["incline"] = {{"alpha_deg", a}, {"tau_min", lo}, {"tau_max", hi}};
  }
  {
    std::vector<double> k, lo, hi;
    for (int i = 0; i <= 300; ++i) {
      const double cm = 20.0 * i / 300;
      k.push_back(cm);
      lo.push_back(kerb_torque_min(s, cm / 100));
      hi.push_back(kerb_torque_max(s, cm / 100));
    }
    j["kerb"] = {{"kerb_cm", k}, {"tau_min", lo}, {"tau_max", hi}};
  }
  {
    std::vector<double> d, lo, hi;
    StaticsInput t = s;
    for (int i = 0; i <= 300; ++i) {
      t.d_m = 0.10 + 0.20 * i / 300;
      d.push_back(100 * t.d_m);
      lo.push_back(kerb_torque_min(t, 0.10));
      hi.push_back(kerb_torque_max(t, 0.10));
    }
    j["kerb10_vs_d"] = {{"d_cm", d}, {"tau_min", lo}, {"tau_max", hi}};
  }
  j["input"] = {{"weight_n", s.weight_n}, {"d_m", s.d_m}, {"h_m", s.h_m}, {"torque_nm", s.torque_nm}};
  return j;
}

}  // namespace dome::sim
