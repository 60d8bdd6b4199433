#include "sim2d/occupant.h"

#include <Eigen/Geometry>
#include <cmath>

#include "projection/core/error.h"

namespace dome::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRefHeight = 1.735;  // m, de Leva's average (Table 3.2's lengths)

// Table 3.2 (de Leva 1996, Table 3), lengths in m at 1.735 m, the rest in %.
struct SegmentData {
  const char* name;
  double length_m, mass_pct, com_pct, r_s_pct, r_t_pct, r_l_pct;
};
constexpr SegmentData kTrunk{"trunk", 0.6148, 42.57, 49.64, 30.7, 29.2, 14.7};
constexpr SegmentData kHead{"head", 0.2437, 6.68, 48.41, 27.1, 29.5, 26.1};
constexpr SegmentData kUpperArm{"upper_arm", 0.2751, 2.55, 57.54, 27.8, 26.0, 14.8};
constexpr SegmentData kForearm{"forearm", 0.2643, 1.38, 45.59, 26.1, 9.4, 25.7};
constexpr SegmentData kHand{"hand", 0.1701, 0.56, 34.27, 24.4, 15.4, 20.8};
constexpr SegmentData kThigh{"thigh", 0.3685, 14.78, 36.12, 36.9, 36.4, 16.2};
constexpr SegmentData kShank{"shank", 0.4386, 4.81, 43.52, 26.7, 26.3, 9.2};
constexpr SegmentData kFootStar{"foot", 0.0694, 1.29, 50.00, 29.9, 13.9, 27.9};  // ankle -> floor
// Table 3.3, fractions of height.
constexpr double kShoulderWidth = 0.258;
constexpr double kPelvisWidth = 0.192;
constexpr double kMidhMids = 0.4979;  // m at 1.735 m (de Leva's MIDH-MIDS)

enum class Rest { kUp, kDown, kForward };

Eigen::Matrix3d turn(double phi_z_deg, double phi_x_deg) {
  const double z = -phi_z_deg * kPi / 180, x = -phi_x_deg * kPi / 180;
  return (Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Matrix3d point_tensor(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

void check(double v, const char* field, bool positive) {
  if (!std::isfinite(v) || (positive && !(v > 0)))
    throw InputError("", 0, field, positive ? "must be a positive finite number" : "must be a finite number");
}

struct Builder {
  const OccupantOptions& o;
  double scale;  // height / 1.735
  std::vector<OccupantSegment> out;

  // Adds the segment starting at `origin`; returns its end joint.
  Eigen::Vector3d add(const SegmentData& d, int side, const Eigen::Vector3d& origin, Rest rest, double phi_z,
                      double phi_x, double com_fraction) {
    OccupantSegment s;
    s.name = d.name;
    s.side = side;
    s.mass_kg = o.mass_kg * d.mass_pct / 100;
    const double len = d.length_m * scale;
    const Eigen::Vector3d dir = rest == Rest::kUp     ? Eigen::Vector3d::UnitY()
                                : rest == Rest::kDown ? Eigen::Vector3d(-Eigen::Vector3d::UnitY())
                                                      : Eigen::Vector3d::UnitZ();
    Eigen::Matrix3d r = turn(phi_z, phi_x);
    // Right side: the mirror image in X of the left (M R M with M = diag(-1, 1, 1)).
    const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
    if (side < 0) r = mirror * r * mirror;
    const Eigen::Vector3d v = r * dir * len;
    s.origin = origin;
    s.end = origin + v;
    s.com = origin + com_fraction * v;
    const double i_s = s.mass_kg * std::pow(d.r_s_pct / 100 * len, 2);
    const double i_t = s.mass_kg * std::pow(d.r_t_pct / 100 * len, 2);
    const double i_l = s.mass_kg * std::pow(d.r_l_pct / 100 * len, 2);
    // Before the turn: r_S about X, r_L about Y, r_T about Z, for every segment (see occupant.h).
    const Eigen::Vector3d diag(i_s, i_l, i_t);
    s.inertia_own_com = r * diag.asDiagonal() * r.transpose();
    out.push_back(s);
    return s.end;
  }
};

}  // namespace

Eigen::Matrix3d inertia_about(const RigidBody& b, const Eigen::Vector3d& point) {
  return b.inertia_kgm2 + point_tensor(b.mass_kg, b.com_m - point);
}

RigidBody combine(const std::vector<RigidBody>& bodies) {
  RigidBody c;
  for (const RigidBody& b : bodies) {
    c.mass_kg += b.mass_kg;
    c.com_m += b.mass_kg * b.com_m;
  }
  if (c.mass_kg > 0) c.com_m /= c.mass_kg;
  for (const RigidBody& b : bodies) c.inertia_kgm2 += inertia_about(b, c.com_m);
  return c;
}

void OccupantOptions::validate() const {
  const OccupantOptions& o = *this;
  if (!(o.mass_kg > 0) || !std::isfinite(o.mass_kg))
    throw InputError("", 0, "mass_kg", "must be a positive body mass in kg");
  if (!(o.height_m > 0) || !std::isfinite(o.height_m)) {
    throw InputError("", 0, "height_m", "must be a positive body height in m");
  }
  const std::pair<double, const char*> angles[] = {
      {o.upper_arm_phi_z_deg, "upper_arm_phi_z_deg"}, {o.upper_arm_phi_x_deg, "upper_arm_phi_x_deg"},
      {o.forearm_phi_z_deg, "forearm_phi_z_deg"},     {o.forearm_phi_x_deg, "forearm_phi_x_deg"},
      {o.hand_phi_z_deg, "hand_phi_z_deg"},           {o.hand_phi_x_deg, "hand_phi_x_deg"},
      {o.thigh_phi_z_deg, "thigh_phi_z_deg"},         {o.thigh_phi_x_deg, "thigh_phi_x_deg"},
      {o.shank_phi_z_deg, "shank_phi_z_deg"},         {o.shank_phi_x_deg, "shank_phi_x_deg"},
      {o.foot_phi_z_deg, "foot_phi_z_deg"},           {o.foot_phi_x_deg, "foot_phi_x_deg"}};
  for (const auto& a : angles) check(a.first, a.second, false);
}

Occupant seated_occupant(const OccupantOptions& o) {
  o.validate();

  Builder b{o, o.height_m / kRefHeight, {}};
  const double h = o.height_m;
  // Trunk MIDH -> CERV; de Leva's CoM fraction is from CERV, the thesis's from MIDH.
  const double trunk_f = o.thesis_com_ends ? kTrunk.com_pct / 100 : 1 - kTrunk.com_pct / 100;
  const Eigen::Vector3d cerv = b.add(kTrunk, 0, Eigen::Vector3d::Zero(), Rest::kUp, 0, 0, trunk_f);
  // Head CERV -> VERT; de Leva's CoM fraction is from VERT.
  const double head_f = o.thesis_com_ends ? kHead.com_pct / 100 : 1 - kHead.com_pct / 100;
  b.add(kHead, 0, cerv, Rest::kUp, 0, 0, head_f);
  for (int side : {+1, -1}) {
    const Eigen::Vector3d sjc(side * kShoulderWidth * h / 2, kMidhMids * b.scale, 0);
    const Eigen::Vector3d ejc = b.add(kUpperArm, side, sjc, Rest::kDown, o.upper_arm_phi_z_deg,
                                      o.upper_arm_phi_x_deg, kUpperArm.com_pct / 100);
    const Eigen::Vector3d wjc = b.add(kForearm, side, ejc, Rest::kForward, o.forearm_phi_z_deg,
                                      o.forearm_phi_x_deg, kForearm.com_pct / 100);
    b.add(kHand, side, wjc, Rest::kForward, o.hand_phi_z_deg, o.hand_phi_x_deg, kHand.com_pct / 100);
    const Eigen::Vector3d hjc(side * kPelvisWidth * h / 2, 0, 0);
    const Eigen::Vector3d kjc =
        b.add(kThigh, side, hjc, Rest::kDown, o.thigh_phi_z_deg, o.thigh_phi_x_deg, kThigh.com_pct / 100);
    const Eigen::Vector3d ajc =
        b.add(kShank, side, kjc, Rest::kDown, o.shank_phi_z_deg, o.shank_phi_x_deg, kShank.com_pct / 100);
    b.add(kFootStar, side, ajc, Rest::kDown, o.foot_phi_z_deg, o.foot_phi_x_deg, kFootStar.com_pct / 100);
  }

  Occupant occ;
  std::vector<RigidBody> parts;
  for (const OccupantSegment& s : b.out) parts.push_back({s.mass_kg, s.com, s.inertia_own_com});
  occ.body = combine(parts);
  for (OccupantSegment& s : b.out)
    s.inertia_body_com = inertia_about({s.mass_kg, s.com, s.inertia_own_com}, occ.body.com_m);
  occ.segments = std::move(b.out);
  return occ;
}

RigidBody thesis_chassis() {
  RigidBody c;
  c.mass_kg = 63.0;
  c.com_m = Eigen::Vector3d(0.0, -0.3742, 0.0875);
  c.inertia_kgm2 << 13.028, 0.001, 0.000,  //
      0.001, 5.544, -3.619,                //
      0.000, -3.619, 12.212;
  return c;
}

Eigen::Vector3d thesis_occupant_com_in_chair() { return Eigen::Vector3d(0.0, 0.0099, 0.1385); }

RigidBody place(const RigidBody& occ, const Eigen::Vector3d& com_in_chair) {
  RigidBody r = occ;
  r.com_m = com_in_chair;
  return r;
}

Table35 thesis_table35_arithmetic(const RigidBody& chassis, const Occupant& occupant,
                                  const Eigen::Vector3d& occupant_com_in_chair) {
  const RigidBody placed = place(occupant.body, occupant_com_in_chair);
  Table35 t;
  t.total = combine({chassis, placed});  // mass and CoM: the thesis has these right
  t.chassis = chassis;
  t.occupant = placed;
  // The common CoM's coordinates, used as a point of the occupant frame.
  t.occupant.inertia_kgm2 = inertia_about(occupant.body, t.total.com_m);
  t.total.inertia_kgm2 = t.chassis.inertia_kgm2 + t.occupant.inertia_kgm2;
  return t;
}

}  // namespace dome::sim
