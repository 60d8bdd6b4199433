// Statics (thesis section 3.4): the thesis's figures, and other chairs against
// an independent calculation (moments of the weight about the contact points,
// from rotated vectors, and a different root finder).
#include "sim2d/statics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "projection/core/error.h"
#include "projection/core/units.h"

namespace dome::sim {
namespace {

TEST(Statics, ReproducesTheThesisFigures) {
  StaticsInput s;  // W = 128.7 kg x g, d = 0.1813, h = 0.4025 (eq. 3.5), 140 N m
  const StaticsResult r = solve_statics(s);
  EXPECT_NEAR(r.incline_ceiling_deg, 17.86, 0.005);        // Fig. 3.6
  EXPECT_NEAR(r.incline_ceiling_torque_nm, 61.97, 0.005);  // Fig. 3.6
  // Fig. 3.9: 8.12 cm (the exact intercept is 8.127 cm; the thesis truncates).
  EXPECT_NEAR(r.kerb_ceiling_cm, 8.12, 0.01);
  // Fig. 3.10: 20.49 cm (exactly 20.480 cm with these inputs; the thesis read
  // it off its graph).
  EXPECT_NEAR(r.kerb10_min_d_cm, 20.49, 0.011);
  EXPECT_NEAR(kerb_angle(s, 0.10) / kDeg, 12.65, 0.005);  // section 3.4.2
  // Eq. 3.17: alpha = 0.132 + asin(2.203 (h_K - 0.06)).
  EXPECT_NEAR(kerb_angle(s, 0.08), 0.132 + std::asin(2.203 * 0.02), 1e-3);
  // Adjusted centre of mass (eq. 3.24) and 140 N m (eq. 3.23): Figs. 3.11, 3.12.
  s.d_m = 0.2313;
  const StaticsResult a = solve_statics(s);
  EXPECT_NEAR(a.max_incline_deg, 16.06, 0.005);
  EXPECT_NEAR(a.max_kerb_cm, 11.3, 0.05);
}

// The thesis states each limit at its digits on the safe side: ceilings
// rounded down, the required d rounded up. Nearest rounding would give 17.86,
// 8.13, 20.48, 16.07 (or 16.06) and 11.4 (or 11.3): it misses 8.12 and 20.49.
TEST(Statics, StatesTheThesisFiguresToTheirDigits) {
  StaticsInput s;
  const nlohmann::json j = stated_results(solve_statics(s));
  EXPECT_EQ(j["incline_ceiling_deg"], "17.86");        // Fig. 3.6
  EXPECT_EQ(j["incline_ceiling_torque_nm"], "61.97");  // Fig. 3.6
  EXPECT_EQ(j["kerb_ceiling_cm"], "8.12");             // Fig. 3.9
  EXPECT_EQ(j["kerb10_min_d_cm"], "20.49");            // Fig. 3.10
  s.d_m = 0.2313;
  const nlohmann::json a = stated_results(solve_statics(s));
  EXPECT_EQ(a["max_incline_deg"], "16.06");  // Fig. 3.11
  EXPECT_EQ(a["max_kerb_cm"], "11.3");       // Fig. 3.12
}

TEST(Statics, StatedRoundsToTheSafeSide) {
  EXPECT_EQ(stated(8.127, 2, StatedSide::kDown), "8.12");
  EXPECT_EQ(stated(20.4803, 2, StatedSide::kUp), "20.49");
  EXPECT_EQ(stated(61.9699, 2, StatedSide::kNearest), "61.97");
  // A value on a digit stays there despite floating-point noise.
  EXPECT_EQ(stated(0.1 + 0.2, 1, StatedSide::kUp), "0.3");
  EXPECT_EQ(stated(0.7 - 1e-15, 1, StatedSide::kDown), "0.7");
  EXPECT_EQ(stated(-1.25, 1, StatedSide::kDown), "-1.3");
  EXPECT_EQ(stated(std::nan(""), 2, StatedSide::kDown), "");
}

// Independent: put the chair's points in 2-D, rotate them by the angle, and
// take moments of the weight about the points of support.
struct Independent {
  double w, d, h, r, rf, fx, drop;
  // Incline: the chair tips about the rear contact when the CoM's horizontal
  // offset from the rear axle reaches zero... the motor torque that lifts the
  // castors is the moment of W about the axle: W * (horizontal CoM offset).
  double incline_max(double a) const {
    const double cx = d * std::cos(a) - h * std::sin(a);  // CoM rotated by the slope
    return w * cx;
  }
  double incline_min(double a) const { return w * std::sin(a) * r; }
  double kerb_min(double k) const {
    // Front wheel centre on the kerb: rotate the chair about the rear axle
    // until that centre is r_F above the kerb, found by a scan.
    const double l = std::hypot(fx, drop);
    const double base = std::atan2(-drop, fx);
    const double a = std::asin((k + rf - r) / l) - base;
    const double fcx = l * std::cos(base + a);  // front contact, horizontal from rear axle
    const double cmx = d * std::cos(a) - h * std::sin(a);
    const double w_rear = w * (1 - cmx / fcx);  // moments about the front contact
    const double arm = std::sqrt(r * r - (r - k) * (r - k));
    return w_rear * arm;
  }
  double kerb_max(double k) const {
    const double l = std::hypot(fx, drop);
    const double a = std::asin((k + rf - r) / l) - std::atan2(-drop, fx);
    return incline_max(a);
  }
};

// Regula falsi (Illinois) from a coarse scan: a different root finder.
template <class F>
double root(F f, double a, double b) {
  double x0 = a, f0 = f(a);
  for (int i = 1; i <= 400; ++i) {
    double x1 = a + (b - a) * i / 400, f1 = f(x1);
    if ((f0 > 0) != (f1 > 0)) {
      double lo = x0, flo = f0, hi = x1, fhi = f1;
      for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
        const double m = (lo * fhi - hi * flo) / (fhi - flo), fm = f(m);
        if ((fm > 0) == (flo > 0)) {
          lo = m;
          flo = fm;
          fhi /= 2;
        } else {
          hi = m;
          fhi = fm;
          flo /= 2;
        }
        if (fm == 0) return m;
      }
      return 0.5 * (lo + hi);
    }
    x0 = x1;
    f0 = f1;
  }
  return std::nan("");
}

TEST(Statics, OtherChairsAgreeWithAnIndependentCalculation) {
  struct Case {
    double mass, d, h, r, rf, fx, drop, torque;
  };
  const Case cases[] = {{100, 0.15, 0.35, 0.17, 0.09, 0.42, 0.08, 100},
                        {150, 0.25, 0.45, 0.16, 0.10, 0.50, 0.06, 180},
                        {90, 0.20, 0.30, 0.15, 0.10, 0.40, 0.05, 60}};
  for (const Case& c : cases) {
    StaticsInput s{c.mass * 9.81, c.d, c.h, c.r, c.rf, c.fx, c.drop, c.torque};
    const Independent in{c.mass * 9.81, c.d, c.h, c.r, c.rf, c.fx, c.drop};
    const StaticsResult r = solve_statics(s);
    const double a = root([&](double x) { return in.incline_max(x) - in.incline_min(x); }, 0, 1.5);
    EXPECT_NEAR(r.incline_ceiling_deg, a / kDeg, 1e-6);
    EXPECT_NEAR(r.incline_ceiling_torque_nm, in.incline_min(a), 1e-6);
    const double k = root([&](double x) { return in.kerb_min(x) - in.kerb_max(x); }, 0.001, 2 * c.r - 0.001);
    EXPECT_NEAR(r.kerb_ceiling_cm, 100 * k, 1e-5);
    const double tip = root([&](double x) { return in.incline_max(x) - c.torque; }, 0, 1.5);
    const double weak = std::asin(std::min(1.0, c.torque / (c.mass * 9.81 * c.r)));
    EXPECT_NEAR(r.max_incline_deg, std::min(tip, weak) / kDeg, 1e-6);
    for (double kk : {0.05, 0.08, 0.11}) {
      EXPECT_NEAR(kerb_torque_min(s, kk), in.kerb_min(kk), 1e-9);
      EXPECT_NEAR(kerb_torque_max(s, kk), in.kerb_max(kk), 1e-9);
    }
  }
}

TEST(Statics, FromAChair) {
  const StaticsInput s = statics_input(thesis_chair());
  EXPECT_NEAR(s.weight_n, 128.7 * 9.81, 1e-9);
  EXPECT_EQ(s.d_m, 0.2313);
  EXPECT_NEAR(solve_statics(s).max_incline_deg, 16.06, 0.005);
}

TEST(Statics, ImpossibleInputIsBadInput) {
  StaticsInput s;
  s.d_m = -0.1;
  EXPECT_THROW(solve_statics(s), InputError);
  s = StaticsInput{};
  s.weight_n = 0;
  EXPECT_THROW(solve_statics(s), InputError);
}

}  // namespace
}  // namespace dome::sim
