// Seated occupant (thesis section 3.3): Table 3.4's segments, eq. 3.5 / Table
// 3.5's combined CoM and yaw inertia, the parallel-axis combination against a
// brute-force point-mass cloud (eq. 3.4 summed directly), and scaling.
#include "sim2d/occupant.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <random>

#include "projection/core/error.h"

namespace dome::sim {
namespace {

struct Row {  // Table 3.4, left side
  const char* name;
  double origin[3], end[3], com[3];
  double i[6];  // xx xy xz yy yz zz, about the body CoM
};
const Row kTable34[] = {
    {"trunk", {0, 0, 0}, {0, 0.6148, 0}, {0, 0.3052, 0}, {1.544, 0.000, 0.000, 0.471, 0.299, 1.199}},
    {"head", {0, 0.6148, 0}, {0, 0.8585, 0}, {0, 0.7328, 0}, {1.277, 0.000, 0.000, 0.057, 0.221, 1.240}},
    {"upper_arm",
     {0.2238, 0.4979, 0},
     {0.2716, 0.2311, 0.0470},
     {0.2513, 0.3444, 0.0271},
     {0.055, -0.060, 0.028, 0.111, 0.018, 0.145}},
    {"forearm",
     {0.2716, 0.2311, 0.0470},
     {0.2716, 0.2311, 0.3113},
     {0.2716, 0.2311, 0.1675},
     {0.010, -0.010, -0.016, 0.071, -0.002, 0.065}},
    {"hand",
     {0.2716, 0.2311, 0.3113},
     {0.2716, 0.2311, 0.4814},
     {0.2716, 0.2311, 0.3696},
     {0.027, -0.004, -0.026, 0.051, -0.004, 0.026}},
    {"thigh",
     {0.1666, 0, 0},
     {0.1666, 0.0640, 0.3629},
     {0.1666, 0.0231, 0.1311},
     {0.433, 0.254, -0.050, 0.424, 0.217, 0.705}},
    {"shank",
     {0.1666, 0.0640, 0.3629},
     {0.1666, -0.3679, 0.4391},
     {0.1666, -0.1240, 0.3960},
     {0.598, 0.156, -0.148, 0.352, 0.284, 0.416}},
    {"foot",
     {0.1666, -0.3679, 0.4391},
     {0.1666, -0.4363, 0.4511},
     {0.1666, -0.4021, 0.4451},
     {0.380, 0.079, -0.046, 0.121, 0.163, 0.303}},
};

const OccupantSegment& find(const Occupant& o, const std::string& name, int side) {
  for (const OccupantSegment& s : o.segments)
    if (s.name == name && (s.side == side || s.side == 0)) return s;
  throw std::runtime_error("no segment " + name);
}

TEST(Occupant, ReproducesTable34) {
  const Occupant o = seated_occupant();
  ASSERT_EQ(o.segments.size(), 14u);
  EXPECT_NEAR(o.body.mass_kg, 61.9, 0.01);  // Table 3.2's masses sum to 99.99 %
  const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (const Row& row : kTable34) {
    const OccupantSegment& s = find(o, row.name, +1);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.origin[k], row.origin[k], 0.002) << row.name << " origin " << k;
      EXPECT_NEAR(s.end[k], row.end[k], 0.002) << row.name << " end " << k;
      EXPECT_NEAR(s.com[k], row.com[k], 0.002) << row.name << " com " << k;
    }
    for (int e = 0; e < 6; ++e) {
      const bool thigh_bad = std::string(row.name) == "thigh" && (e == 4 || e == 5);
      if (thigh_bad) continue;  // see ThighRowOfTable34IsNotARotatedTensor
      const double mine = s.inertia_body_com(idx[e][0], idx[e][1]), theirs = row.i[e];
      EXPECT_NEAR(mine, theirs, std::max(0.02 * std::abs(theirs), 0.005)) << row.name << " I" << e;
    }
  }
  // Right side: the mirror image in X.
  for (const char* n : {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"}) {
    const OccupantSegment& l = find(o, n, +1);
    const OccupantSegment& r = find(o, n, -1);
    EXPECT_NEAR(r.com.x(), -l.com.x(), 1e-12) << n;
    EXPECT_NEAR(r.com.y(), l.com.y(), 1e-12) << n;
    EXPECT_NEAR(r.inertia_body_com(0, 1), -l.inertia_body_com(0, 1), 1e-12) << n;
    EXPECT_NEAR(r.inertia_body_com(1, 2), l.inertia_body_com(1, 2), 1e-12) << n;
  }
  // Sum of Table 3.4 (left limbs doubled): Iyy 2.79 (the yaw entry).
  EXPECT_NEAR(o.body.inertia_kgm2(1, 1), 2.79, 0.02);
  EXPECT_NEAR(o.body.com_m.x(), 0, 1e-12);
}

// The thigh row's Izz (0.705) and Iyz (0.217) of Table 3.4 cannot come from any
// rotation of the thigh's principal tensor: a rotation keeps the trace, and the
// table's trace minus the parallel-axis part (2 m |d|^2) exceeds the principal
// moments' sum (m L^2 (r_S^2 + r_T^2 + r_L^2)) by 0.16 kg m^2. Our Ixx, Ixy, Ixz
// and Iyy of the thigh do match the table (checked above).
TEST(Occupant, ThighRowOfTable34IsNotARotatedTensor) {
  const Occupant o = seated_occupant();
  const OccupantSegment& s = find(o, "thigh", +1);
  const Row& row = kTable34[5];
  const double pa_trace = 2 * s.mass_kg * (s.com - o.body.com_m).squaredNorm();
  const double principal = s.inertia_own_com.trace();
  EXPECT_NEAR(principal, s.mass_kg * std::pow(0.3685, 2) * (0.369 * 0.369 + 0.364 * 0.364 + 0.162 * 0.162),
              1e-9);
  const double table_trace = row.i[0] + row.i[3] + row.i[5];
  EXPECT_GT(table_trace - pa_trace - principal, 0.15);
  EXPECT_NEAR(s.inertia_body_com.trace(), pa_trace + principal, 1e-12);
}

TEST(Occupant, CombinedWithTheChassisReproducesTable35) {
  const Occupant o = seated_occupant();
  const RigidBody c = combine({thesis_chassis(), place(o.body, thesis_occupant_com_in_chair())});
  EXPECT_NEAR(c.mass_kg, 124.9, 0.02);
  EXPECT_NEAR(c.com_m.x(), 0.0, 0.001);  // eq. 3.5a
  EXPECT_NEAR(c.com_m.y(), -0.1838, 0.001);
  EXPECT_NEAR(c.com_m.z(), 0.1128, 0.001);
  // Yaw (Maya Y, vertical) entry of eq. 3.5b, the one the simulation uses
  // (SPEC §9): 8.345 kg m^2; measured 8.409 (+0.8 %).
  EXPECT_NEAR(c.inertia_kgm2(1, 1), 8.345, 0.02 * 8.345);
  // Ixx and Izz do NOT match eq. 3.5b (27.513, 26.618): Table 3.5's occupant
  // row (14.485, 14.406) is not what Table 3.4's segments sum to (5.82, 5.44
  // about the body CoM), so we get 23.53 and 22.25. Pin ours so a change shows.
  EXPECT_NEAR(c.inertia_kgm2(0, 0), 23.53, 0.05);
  EXPECT_NEAR(c.inertia_kgm2(2, 2), 22.25, 0.05);
}

// Why Ixx and Izz of eq. 3.5b cannot be reproduced by a correct calculation:
// Table 3.5 is not consistent with itself. Its "Chassis + Occupant" row is the
// plain sum of the two rows above it, entry by entry, which is right only if
// both rows are about the common CoM (as its caption says); but its chassis
// row is Table 3.1's tensor about the chassis's own CoM, 0.19 m away. Moving
// the rows to the common CoM correctly, under either reading of the occupant
// row, gives an Ixx of 29.8 or 32.2, not 27.513. Only the yaw entry (Iyy,
// which the planar simulation uses) is nearly unaffected by the shift.
TEST(Occupant, Table35IsThePlainSumOfRowsAboutDifferentPoints) {
  const double chassis35[4] = {13.028, 5.544, -3.619, 12.212};  // Ixx Iyy Iyz Izz
  const double occupant35[4] = {14.485, 2.801, 2.204, 14.406};
  const double total35[4] = {27.513, 8.345, -1.414, 26.618};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(chassis35[k] + occupant35[k], total35[k], 0.0015) << k;
  // Table 3.1's chassis, "with respect to the CoM of the entire Chassis".
  const RigidBody c = thesis_chassis();
  EXPECT_NEAR(c.inertia_kgm2(0, 0), 13.03, 0.005);
  EXPECT_NEAR(c.inertia_kgm2(1, 1), 5.54, 0.005);
  EXPECT_NEAR(c.inertia_kgm2(2, 2), 12.21, 0.005);
  RigidBody o;
  o.mass_kg = 61.9;
  o.com_m = thesis_occupant_com_in_chair();
  o.inertia_kgm2 << occupant35[0], 0, 0, 0, occupant35[1], occupant35[2], 0, occupant35[2], occupant35[3];
  // Reading 1: the occupant row is about the occupant's own CoM.
  const RigidBody both = combine({c, o});
  EXPECT_NEAR(both.com_m.y(), -0.1838, 0.001);
  EXPECT_NEAR(both.inertia_kgm2(0, 0), 32.20, 0.02);
  // Reading 2: it is already about the common CoM; only the chassis moves.
  const double shifted_chassis_ixx = inertia_about(c, both.com_m)(0, 0);
  EXPECT_NEAR(shifted_chassis_ixx + occupant35[0], 29.84, 0.02);
  // Either way, far from 27.513; the yaw entry moves by < 0.1 kg m^2.
  EXPECT_GT(std::abs(both.inertia_kgm2(0, 0) - total35[0]) / total35[0], 0.08);
  EXPECT_LT(std::abs(both.inertia_kgm2(1, 1) - total35[1]), 0.1);
}

// The thesis's own arithmetic, reconstructed (see thesis_table35_arithmetic),
// gives every entry of Table 3.5 from our occupant within 2 %: the slips, not
// the body-segment data, are why the correct Ixx and Izz differ.
TEST(Occupant, ThesisArithmeticReproducesTable35) {
  const Table35 t =
      thesis_table35_arithmetic(thesis_chassis(), seated_occupant(), thesis_occupant_com_in_chair());
  const double occupant35[4] = {14.485, 2.801, 2.204, 14.406};  // Ixx Iyy Iyz Izz
  const double total35[4] = {27.513, 8.345, -1.414, 26.618};
  auto entries = [](const Eigen::Matrix3d& m) {
    return std::array<double, 4>{m(0, 0), m(1, 1), m(1, 2), m(2, 2)};
  };
  const auto occ = entries(t.occupant.inertia_kgm2), tot = entries(t.total.inertia_kgm2);
  for (int k : {0, 1, 3}) {  // the moments of inertia
    EXPECT_NEAR(tot[k], total35[k], 0.02 * std::abs(total35[k])) << "total " << k;
    // The occupant's Izz carries the thigh row's excess (see above): 2.2 %.
    EXPECT_NEAR(occ[k], occupant35[k], (k == 3 ? 0.025 : 0.02) * std::abs(occupant35[k])) << "occupant " << k;
  }
  // Iyz: ours 1.82 against 2.204, all of it the thigh row of Table 3.4 (its
  // Iyz 0.217 is not a rotated tensor either). With Table 3.4's own rows as
  // the occupant's tensor, the same arithmetic gives every entry to 0.5 %.
  Occupant from_table = seated_occupant();
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Row& row : kTable34) {
    Eigen::Matrix3d m;
    m << row.i[0], row.i[1], row.i[2], row.i[1], row.i[3], row.i[4], row.i[2], row.i[4], row.i[5];
    const bool centre = std::string(row.name) == "trunk" || std::string(row.name) == "head";
    sum += m;
    if (!centre) {  // the right side: mirrored in X
      m(0, 1) = -m(0, 1), m(1, 0) = -m(1, 0), m(0, 2) = -m(0, 2), m(2, 0) = -m(2, 0);
      sum += m;
    }
  }
  from_table.body.inertia_kgm2 = sum;
  const Table35 u = thesis_table35_arithmetic(thesis_chassis(), from_table, thesis_occupant_com_in_chair());
  const auto occ_t = entries(u.occupant.inertia_kgm2), tot_t = entries(u.total.inertia_kgm2);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(tot_t[k], total35[k], 0.005 * std::abs(total35[k])) << "total from Table 3.4 " << k;
    EXPECT_NEAR(occ_t[k], occupant35[k], 0.005 * std::abs(occupant35[k])) << "occupant from Table 3.4 " << k;
  }
  EXPECT_NEAR(t.total.mass_kg, 124.9, 0.02);
  EXPECT_NEAR(t.total.com_m.y(), -0.1838, 0.001);
  EXPECT_NEAR(t.total.com_m.z(), 0.1128, 0.001);
  // And the correct combination differs from it only by the two slips.
  const RigidBody right =
      combine({thesis_chassis(), place(seated_occupant().body, thesis_occupant_com_in_chair())});
  EXPECT_GT(t.total.inertia_kgm2(0, 0) - right.inertia_kgm2(0, 0), 3.5);
  EXPECT_LT(std::abs(t.total.inertia_kgm2(1, 1) - right.inertia_kgm2(1, 1)), 0.1);
}

// Six point masses m/6 at +-sqrt(3 lambda_k / m) along the principal axes of
// the second-moment matrix S = tr(I)/2 E - I reproduce the body's tensor.
std::vector<std::pair<double, Eigen::Vector3d>> cloud(const RigidBody& b) {
  const Eigen::Matrix3d s = 0.5 * b.inertia_kgm2.trace() * Eigen::Matrix3d::Identity() - b.inertia_kgm2;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
  std::vector<std::pair<double, Eigen::Vector3d>> pts;
  for (int k = 0; k < 3; ++k) {
    const double a = std::sqrt(std::max(0.0, 3 * es.eigenvalues()[k] / b.mass_kg));
    for (int sgn : {-1, 1}) pts.push_back({b.mass_kg / 6, b.com_m + sgn * a * es.eigenvectors().col(k)});
  }
  return pts;
}

// Eq. 3.4 summed directly over all points, about their own mass centre.
RigidBody brute(const std::vector<std::pair<double, Eigen::Vector3d>>& pts) {
  RigidBody r;
  for (const auto& p : pts) {
    r.mass_kg += p.first;
    r.com_m += p.first * p.second;
  }
  r.com_m /= r.mass_kg;
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.second - r.com_m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r.inertia_kgm2(i, j) += p.first * ((i == j ? d.squaredNorm() : 0) - d[i] * d[j]);
  }
  return r;
}

TEST(Occupant, ParallelAxisAgreesWithAPointCloud) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<RigidBody> bodies;
    std::vector<std::pair<double, Eigen::Vector3d>> pts;
    for (int n = 0; n < 4; ++n) {
      RigidBody b;
      b.mass_kg = 1 + 10 * (u(rng) + 1);
      b.com_m = Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Matrix3d rot =
          Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      const Eigen::Vector3d half(0.2 + 0.1 * u(rng), 0.3 + 0.1 * u(rng), 0.1 + 0.05 * u(rng));  // a box
      const Eigen::Vector3d h2 = half.cwiseProduct(half);
      const Eigen::Vector3d pm =
          b.mass_kg / 3 * Eigen::Vector3d(h2.y() + h2.z(), h2.x() + h2.z(), h2.x() + h2.y());
      b.inertia_kgm2 = rot * pm.asDiagonal() * rot.transpose();
      bodies.push_back(b);
      for (const auto& p : cloud(b)) pts.push_back(p);
    }
    const RigidBody c = combine(bodies);
    const RigidBody d = brute(pts);
    EXPECT_NEAR(c.mass_kg, d.mass_kg, 1e-9);
    EXPECT_LT((c.com_m - d.com_m).norm(), 1e-12);
    EXPECT_LT((c.inertia_kgm2 - d.inertia_kgm2).cwiseAbs().maxCoeff(), 1e-9 * c.inertia_kgm2.norm());
  }
  // And the occupant itself: its 14 segments as clouds.
  const Occupant o = seated_occupant();
  std::vector<std::pair<double, Eigen::Vector3d>> pts;
  for (const OccupantSegment& s : o.segments)
    for (const auto& p : cloud({s.mass_kg, s.com, s.inertia_own_com})) pts.push_back(p);
  const RigidBody d = brute(pts);
  EXPECT_LT((o.body.com_m - d.com_m).norm(), 1e-12);
  EXPECT_LT((o.body.inertia_kgm2 - d.inertia_kgm2).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Occupant, ScalesWithMassAndHeight) {
  const Occupant a = seated_occupant();
  OccupantOptions o;
  o.mass_kg = 2 * 61.9;
  const Occupant b = seated_occupant(o);
  EXPECT_LT((b.body.inertia_kgm2 - 2 * a.body.inertia_kgm2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((b.body.com_m - a.body.com_m).norm(), 1e-12);
  o.mass_kg = 61.9;
  o.height_m = 1.735 * 1.1;
  const Occupant c = seated_occupant(o);
  EXPECT_LT((c.body.inertia_kgm2 - 1.21 * a.body.inertia_kgm2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.body.com_m - 1.1 * a.body.com_m).norm(), 1e-12);
}

TEST(Occupant, DeLevaComEndsMoveTrunkAndHead) {
  OccupantOptions o;
  o.thesis_com_ends = false;
  const Occupant d = seated_occupant(o);
  EXPECT_NEAR(find(d, "trunk", 0).com.y(), 0.6148 * (1 - 0.4964), 1e-9);
  EXPECT_NEAR(find(d, "head", 0).com.y(), 0.6148 + 0.2437 * (1 - 0.4841), 1e-9);
}

TEST(Occupant, RejectsBadInput) {
  OccupantOptions o;
  o.mass_kg = -1;
  try {
    seated_occupant(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mass_kg");
  }
  o.mass_kg = 60;
  o.height_m = 0;
  EXPECT_THROW(seated_occupant(o), InputError);
  o.height_m = 1.7;
  o.thigh_phi_x_deg = std::nan("");
  EXPECT_THROW(seated_occupant(o), InputError);
}

}  // namespace
}  // namespace dome::sim
