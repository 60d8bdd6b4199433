#pragma once
// Statics of the chair (thesis section 3.4): the motor torque band on an
// incline and at a kerb, and the limits that follow, for any chair and load.
//   incline: tau_min = W r sin(a) (eq. 3.10), tau_max = W (d cos a - h sin a) (eq. 3.13);
//   kerb:    a(h_K) = asin((r - r_F) / |d_RF|) + asin((h_K + r_F - r) / |d_RF|) (eq. 3.15),
//            tau_min = W_RW sqrt(r^2 - (h_K - r)^2) with W_RW from eq. 3.20a (eqs. 3.21-3.22),
//            tau_max = W (d cos a - h sin a) (eq. 3.13 at the kerb's angle).
// W is the weight carried by the rear axle's wheels (128.7 kg x g in the thesis),
// d and h the centre of mass ahead of and above the rear axle, r and r_F the
// wheel radii, d_RF = (x, -drop) the front wheel centre from the rear one.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim2d/chair_params.h"

namespace dome::sim {

struct StaticsInput {
  double weight_n = 128.7 * 9.81;  // W (section 3.4)
  double d_m = 0.1813;             // CoM ahead of the rear axle (eq. 3.5, before the adjustment)
  double h_m = 0.4025;             // CoM above the rear axle
  double rear_radius_m = 0.16;
  double front_radius_m = 0.10;
  double front_x_m = 0.45;     // eq. 3.16
  double front_drop_m = 0.06;  // eq. 3.16
  double torque_nm = 140;      // both motors together (eq. 3.23)

  // Throws InputError naming the field: a positive weight, torque and wheels,
  // the centre of mass between the axles and not below the rear axle.
  void validate() const;
};

// From a chair (its statics mass, CoM, wheels and torque).
StaticsInput statics_input(const ChairParams& p);

double incline_torque_min(const StaticsInput& s, double alpha_rad);
double incline_torque_max(const StaticsInput& s, double alpha_rad);
double kerb_angle(const StaticsInput& s, double kerb_m);
double kerb_torque_min(const StaticsInput& s, double kerb_m);
double kerb_torque_max(const StaticsInput& s, double kerb_m);

struct StaticsResult {
  double incline_ceiling_deg = 0;        // no torque climbs more (tau_min = tau_max)
  double incline_ceiling_torque_nm = 0;  // the torque there
  double max_incline_deg = 0;            // with the given torque
  double kerb_ceiling_cm = 0;            // no torque climbs more
  double kerb_ceiling_torque_nm = 0;
  double max_kerb_cm = 0;      // with the given torque
  double kerb10_min_d_cm = 0;  // smallest d that lets some torque climb a 10 cm kerb (Fig. 3.10)
};

// Throws InputError for inputs without a solution (non-positive weight, a
// centre of mass behind the axle, ...).
StaticsResult solve_statics(const StaticsInput& s);
nlohmann::json to_json(const StaticsResult& r);

// How a limit is stated to a few digits without promising more than holds: a
// ceiling (the steepest incline, the highest kerb) is rounded down, a
// requirement (the smallest d) rounded up, a value that is neither to nearest.
enum class StatedSide { kDown, kUp, kNearest };
std::string stated(double value, int decimals, StatedSide side);

// The results at the thesis's digits, each on its safe side (section 3.4):
// incline ceiling 17.86 (exactly 17.8647), its torque 61.97, kerb ceiling 8.12
// (8.127), d for a 10 cm kerb 20.49 (20.480), and with d = 0.2313 m and 140 N m
// 16.06 (16.065) and 11.3 (11.35). The thesis's figures follow this rule
// throughout, which explains the digits that nearest rounding would not give.
// Keys as to_json(); values are strings so the digits survive.
nlohmann::json stated_results(const StaticsResult& r);

// Curves of the thesis's Figs. 3.6 and 3.9-3.12, for plotting:
// {"incline": {"alpha_deg": [...], "tau_min": [...], "tau_max": [...]},
//  "kerb": {"kerb_cm": [...], ...}, "kerb10_vs_d": {"d_cm": [...], ...}}.
nlohmann::json statics_curves(const StaticsInput& s);

}  // namespace dome::sim
