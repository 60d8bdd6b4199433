#pragma once
// A seated occupant's centre of mass and inertia tensor from body-segment
// data, and its combination with the chassis (thesis section 3.3).
//
// Data: de Leva (1996) via thesis Table 3.2 (relative masses, CoM positions
// and radii of gyration r_S, r_T, r_L as fractions of segment length), Table
// 3.3 (shoulder width 25.8 %, pelvis width 19.2 % of height, MIDH-MIDS 497.9
// mm) and the seated joint angles of Table 3.4 (OccupantOptions' defaults).
// Segment lengths scale with height / 1.735 m, masses with body mass.
//
// Conventions (Maya axes, as Tables 3.1-3.5): Y up, X to the occupant's left,
// Z forward. The occupant's origin is MIDH, the point midway between the hip
// joint centres. Each segment is a vector from its origin joint, chained
// (trunk MIDH->CERV, head on top of it; upper arm from the shoulder joint at
// (+-shoulder/2, MIDH-MIDS, 0), forearm, hand; thigh from the hip joint at
// (+-pelvis/2, 0, 0), shank, foot as the ankle->floor segment "Foot*"). At
// zero angles a segment points along its rest direction: up for trunk and
// head, down for upper arm, thigh, shank and foot, forward (+Z) for forearm
// and hand (so that Table 3.4's 0,0 forearm lies along Z). The segment is
// then turned by phi_z about Z and by phi_x about X, in that order:
//   v = Rx(-phi_x) Rz(-phi_z) v_rest   (Rx, Rz the right-handed rotations),
// i.e. a positive phi_x swings a hanging segment forward (thigh 100 deg:
// forward and a little up), a negative phi_z swings the left upper arm
// outwards. Angles are absolute (from the rest direction), not relative to
// the parent segment; this reproduces Table 3.4's joint coordinates.
// The segment CoM lies at com_fraction of the vector from its origin joint;
// for trunk and head the thesis measures it from the lower end (MIDH, CERV)
// while de Leva measures it from CERV and VERT: `thesis_com_ends` (default)
// reproduces Table 3.4, false follows de Leva.
// Principal inertia about the segment's own CoM is m r^2 with r_L about the
// segment's long axis, r_S about the sagittal (Z) axis and r_T about the
// transverse (X) axis of the segment in its rest direction (for forearm and
// hand, whose rest direction is Z, r_S is taken about Y); it is rotated into
// place (R I R^T) and moved to the body CoM by the parallel-axis theorem.
// Limbs are on both sides: Table 3.4 lists the left, the right is its mirror
// in X. Tensors are I = sum m (|r|^2 E - r r^T) (products of inertia negative,
// eq. 3.4).
//
// Against the thesis (tests/sim2d/occupant_test.cpp): Table 3.4's segment
// CoMs and tensors are reproduced; the combined CoM of eq. 3.5a and the yaw
// (Y) entry of eq. 3.5b (8.345 kg m^2, SPEC §9) are reproduced within 1 %.
// Table 3.5's occupant Ixx = 14.485 and Izz = 14.406 are NOT consistent with
// Table 3.4: its segments sum to Ixx 5.82, Izz 5.44 kg m^2 about the body CoM
// (8.18, 7.76 about the common CoM), so the thesis's X and Z entries of eq.
// 3.5b (27.513, 26.618) are not reproducible from its own data (we get 23.53,
// 22.25); the yaw entry, the one the simulation uses, is (8.409 vs 8.345).
// Table 3.4's thigh Izz (0.705) and Iyz (0.217) are not a rotation of the
// thigh's principal tensor at all (their trace is 0.16 kg m^2 too large);
// every other entry of Table 3.4 is reproduced within 2 % or 0.005 kg m^2.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dome::sim {

// Table 3.4's seated joint angles, degrees; body mass and height.
struct OccupantOptions {
  double mass_kg = 61.9;    // de Leva (1996, Table 4), average young female
  double height_m = 1.735;  // de Leva's average; lengths of Table 3.2 are for this height
  double upper_arm_phi_z_deg = -10;
  double upper_arm_phi_x_deg = 10;
  double forearm_phi_z_deg = 0;
  double forearm_phi_x_deg = 0;
  double hand_phi_z_deg = 0;
  double hand_phi_x_deg = 0;
  double thigh_phi_z_deg = 0;
  double thigh_phi_x_deg = 100;
  double shank_phi_z_deg = 0;
  double shank_phi_x_deg = 10;
  double foot_phi_z_deg = 0;
  double foot_phi_x_deg = 10;
  bool thesis_com_ends = true;  // trunk/head CoM from their lower end, as the thesis (see above)

  // Throws InputError (field "mass_kg", "height_m" or the angle's name) for a
  // non-positive or non-finite mass or height, or a non-finite angle.
  void validate() const;
};

struct OccupantSegment {
  std::string name;  // "trunk", "head", "upper_arm", "forearm", "hand", "thigh", "shank", "foot"
  int side = 0;      // 0 middle, +1 left (+X), -1 right
  double mass_kg = 0;
  Eigen::Vector3d origin{0, 0, 0}, end{0, 0, 0}, com{0, 0, 0};  // m, occupant frame (origin MIDH)
  Eigen::Matrix3d inertia_own_com = Eigen::Matrix3d::Zero();    // kg m^2, about the segment's CoM
  Eigen::Matrix3d inertia_body_com = Eigen::Matrix3d::Zero();  // kg m^2, about the occupant's CoM (Table 3.4)
};

// A rigid body: mass, CoM and inertia tensor about that CoM.
struct RigidBody {
  double mass_kg = 0;
  Eigen::Vector3d com_m{0, 0, 0};
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();
};

struct Occupant {
  RigidBody body;                         // CoM in the occupant frame (origin MIDH), tensor about the CoM
  std::vector<OccupantSegment> segments;  // 14: trunk, head, then each limb segment left and right
};

// Validates the options first.
Occupant seated_occupant(const OccupantOptions& o = {});

// Inertia tensor of `b` about `point` (parallel-axis theorem).
Eigen::Matrix3d inertia_about(const RigidBody& b, const Eigen::Vector3d& point);

// Bodies combined: total mass, common CoM, tensor about the common CoM.
RigidBody combine(const std::vector<RigidBody>& bodies);

// Table 3.5's chassis row (63 kg, CoM (0, -0.3742, 0.0875) m); its tensor
// equals Table 3.1's chassis tensor, which that table gives about the
// chassis's own CoM, and so it is taken here.
RigidBody thesis_chassis();
// Table 3.5's occupant CoM in the chair frame, m.
Eigen::Vector3d thesis_occupant_com_in_chair();

// The occupant `occ` (its frame) moved so that its CoM lies at `com_in_chair`
// (no rotation: both frames share Maya axes).
RigidBody place(const RigidBody& occ, const Eigen::Vector3d& com_in_chair);

// Table 3.5 as the thesis computed it. Its rows are not what the caption says
// ("with respect to the common CoM"), and two slips, reconstructed here from
// the numbers, reproduce every entry from our occupant:
//  - the occupant's tensor is moved by the parallel-axis theorem to the point
//    whose coordinates are the common CoM's chair-frame coordinates, but taken
//    in the occupant's own frame (origin MIDH): a shift of (0, 0.374, -0.014) m
//    instead of (0, 0.194, 0.026) m;
//  - the chassis's tensor is left about the chassis's own CoM (Table 3.1).
// The total is their plain sum. For the simulation use combine(), which is
// right; this exists so that the thesis's Table 3.5 can be checked and its
// difference from the correct values explained.
struct Table35 {
  RigidBody chassis, occupant, total;  // the three rows; CoMs in the chair frame
};
Table35 thesis_table35_arithmetic(const RigidBody& chassis, const Occupant& occupant,
                                  const Eigen::Vector3d& occupant_com_in_chair);

}  // namespace dome::sim
