#include "sim2d/chair_params.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "projection/core/error.h"
#include "projection/core/json.h"

namespace dome::sim {
namespace {

// One table drives reading, writing and listing the numeric fields.
struct Field {
  const char* key;
  double ChairParams::*member;
};

const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"mass_kg", &ChairParams::mass_kg},
      {"yaw_inertia_kgm2", &ChairParams::yaw_inertia_kgm2},
      {"com_x_m", &ChairParams::com_x_m},
      {"com_height_m", &ChairParams::com_height_m},
      {"statics_mass_kg", &ChairParams::statics_mass_kg},
      {"gravity_m_s2", &ChairParams::gravity_m_s2},
      {"drive_wheel_radius_m", &ChairParams::drive_wheel_radius_m},
      {"drive_track_m", &ChairParams::drive_track_m},
      {"tyre_friction", &ChairParams::tyre_friction},
      {"motor_torque_nm", &ChairParams::motor_torque_nm},
      {"top_wheel_speed_rad_s", &ChairParams::top_wheel_speed_rad_s},
      {"motor_time_constant_s", &ChairParams::motor_time_constant_s},
      {"castor_x_m", &ChairParams::castor_x_m},
      {"castor_drop_m", &ChairParams::castor_drop_m},
      {"castor_track_m", &ChairParams::castor_track_m},
      {"castor_wheel_radius_m", &ChairParams::castor_wheel_radius_m},
      {"castor_trail_m", &ChairParams::castor_trail_m},
      {"castor_mass_kg", &ChairParams::castor_mass_kg},
      {"castor_yaw_inertia_kgm2", &ChairParams::castor_yaw_inertia_kgm2},
      {"castor_friction", &ChairParams::castor_friction},
      {"castor_swivel_damping_nms", &ChairParams::castor_swivel_damping_nms},
      {"castor_asymmetry", &ChairParams::castor_asymmetry},
      {"castor_scatter_rad", &ChairParams::castor_scatter_rad},
      {"body_back_m", &ChairParams::body_back_m},
      {"body_front_m", &ChairParams::body_front_m},
      {"body_width_m", &ChairParams::body_width_m},
  };
  return f;
}

}  // namespace

ChairParams thesis_chair() { return ChairParams{}; }

ChairParams front_wheel_drive_chair() {
  ChairParams p;
  p.name = "front-wheel-drive";
  p.castor_x_m = -0.45;  // castors trail the driven axle
  p.com_x_m = -0.20;     // the occupant sits behind the driven wheels
  p.body_back_m = 0.95;
  p.body_front_m = 0.25;
  return p;
}

ChairParams builtin_chair(const std::string& name) {
  if (name == "spectraplus" || name == "thesis") return thesis_chair();
  if (name == "front-wheel-drive" || name == "fwd") return front_wheel_drive_chair();
  throw InputError("", 0, "chair", "unknown chair '" + name + "' (spectraplus, front-wheel-drive, or a .json file)");
}

ChairParams chair_from_json(const JsonValue& j) {
  ChairParams p;
  if (j.has("preset")) p = builtin_chair(j["preset"].string());
  for (const std::string& key : j.keys()) {
    if (key == "preset") continue;
    const JsonValue value = j[key];
    if (key == "name") {
      p.name = value.string();
      continue;
    }
    const auto f = std::find_if(fields().begin(), fields().end(), [&](const Field& f) { return key == f.key; });
    if (f == fields().end()) value.fail("unknown chair parameter");
    p.*f->member = value.number();
  }
  j.check([&] { p.validate(); });
  return p;
}

ChairParams read_chair_file(const std::string& path) { return chair_from_json(JsonDocument::read(path).root()); }

ChairParams load_chair(const std::string& name_or_path) {
  if (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".json")
    return read_chair_file(name_or_path);
  return builtin_chair(name_or_path);
}

nlohmann::json to_json(const ChairParams& p) {
  nlohmann::json j;
  j["name"] = p.name;
  for (const Field& f : fields()) j[f.key] = p.*f.member;
  return j;
}

void ChairParams::validate() const {
  const ChairParams& p = *this;
  auto fail = [](const char* key, const std::string& message) { throw InputError("", 0, key, message); };
  auto positive = [&](const char* key, double v) {
    if (!(v > 0)) fail(key, "must be positive, got " + std::to_string(v));
  };
  auto non_negative = [&](const char* key, double v) {
    if (!(v >= 0)) fail(key, "must not be negative, got " + std::to_string(v));
  };
  positive("mass_kg", p.mass_kg);
  positive("yaw_inertia_kgm2", p.yaw_inertia_kgm2);
  positive("statics_mass_kg", p.statics_mass_kg);
  positive("gravity_m_s2", p.gravity_m_s2);
  positive("drive_wheel_radius_m", p.drive_wheel_radius_m);
  positive("drive_track_m", p.drive_track_m);
  positive("tyre_friction", p.tyre_friction);
  positive("motor_torque_nm", p.motor_torque_nm);
  positive("top_wheel_speed_rad_s", p.top_wheel_speed_rad_s);
  non_negative("motor_time_constant_s", p.motor_time_constant_s);
  positive("castor_track_m", p.castor_track_m);
  positive("castor_wheel_radius_m", p.castor_wheel_radius_m);
  // The trail is how far the contact lies behind the swivel axis: a contact
  // ahead of the axis would make the castor unstable (it flips round).
  if (!(p.castor_trail_m >= 0))
    fail("castor_trail_m", "the castor's contact is ahead of its swivel axis (trail " +
                                 std::to_string(p.castor_trail_m) + " m); use a trail >= 0");
  if (!(p.castor_scatter_rad >= 0 && p.castor_scatter_rad < 0.5))
    fail("castor_scatter_rad", "must be in [0, 0.5) rad");
  positive("castor_mass_kg", p.castor_mass_kg);
  non_negative("castor_yaw_inertia_kgm2", p.castor_yaw_inertia_kgm2);
  positive("castor_friction", p.castor_friction);
  non_negative("castor_swivel_damping_nms", p.castor_swivel_damping_nms);
  if (!(p.castor_asymmetry >= 0 && p.castor_asymmetry < 0.5))
    fail("castor_asymmetry", "must be in [0, 0.5), got " + std::to_string(p.castor_asymmetry));
  if (!(std::abs(p.castor_x_m) > 0.05))
    fail("castor_x_m", "the castors must be at least 0.05 m from the driven axle");
  if (!(2 * p.castor_mass_kg < p.mass_kg)) fail("castor_mass_kg", "the castors weigh more than the chair");
  // The centre of mass must lie between the axles, or the chair tips over.
  const double lo = std::min(0.0, p.castor_x_m), hi = std::max(0.0, p.castor_x_m);
  if (!(p.com_x_m > lo && p.com_x_m < hi))
    fail("com_x_m", "the centre of mass must lie between the driven axle (0) and the castors (" +
                          std::to_string(p.castor_x_m) + " m)");
  positive("body_back_m", p.body_back_m + p.body_front_m);
  positive("body_width_m", p.body_width_m);
  // The castors' swept circles must stay inside the footprint.
  const double reach = p.castor_x_m > 0 ? p.castor_x_m + p.castor_trail_m + p.castor_wheel_radius_m
                                        : -p.castor_x_m + p.castor_trail_m + p.castor_wheel_radius_m;
  const double edge = p.castor_x_m > 0 ? p.body_front_m : p.body_back_m;
  if (reach > edge + 0.3)
    fail(p.castor_x_m > 0 ? "body_front_m" : "body_back_m",
           "the castors reach " + std::to_string(reach) + " m, far beyond the footprint");
}

WheelLoads wheel_loads(const ChairParams& p) {
  // Moments about the driven axle on level ground: N_castors * L = W * d.
  const double w = p.mass_kg * p.gravity_m_s2;
  const double castor_share = p.com_x_m / p.castor_x_m;
  return {w * (1 - castor_share) / 2, w * castor_share / 2};
}

}  // namespace dome::sim
