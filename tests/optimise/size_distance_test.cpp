// Size and distance closed forms (thesis eqs. 4.9-4.12) against exact box
// geometry, both ways, and the ill-conditioning flag near eye height.
#include "optimise/size_distance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "optimise/box_scene.h"
#include "projection/core/error.h"
#include "projection/ideal_lens.h"

namespace dome {
namespace {

// All eight corners of a box, seen from the eye (no occlusion).
BoxCorners all_corners(const SceneBox& b, double eye) {
  BoxCorners c;
  const auto p = box_corners_from_eye(b, eye);
  for (int i = 0; i < kBoxCorners; ++i) c.angles[i] = azel_from_direction(p[i]);
  return c;
}

double true_length(const SceneBox& b, EdgeKind k) {
  return k == EdgeKind::kHeight ? b.height_m : k == EdgeKind::kLength ? b.length_m : b.width_m;
}

TEST(SizeDistance, ExactAnglesGiveTrueSizesBothWays) {
  // Generic boxes (off-centre, above and below the eye) as well as the thesis's.
  std::vector<SceneBox> boxes = thesis_boxes();
  boxes.push_back({"high", 0.3, 1.5, 2.2, 0.7, 0.4, 0.9});
  boxes.push_back({"straddles eye", -2.0, 0.5, 3.1, 1.3, 1.4, 0.6});
  for (const auto& b : boxes) {
    const BoxCorners c = all_corners(b, 1.2);
    const auto sizes = estimate_sizes(c, b.front_distance_m);
    ASSERT_EQ(sizes.size(), 12u) << b.name;
    for (const auto& e : sizes) {
      EXPECT_NEAR(e.length_m, true_length(b, e.kind), 1e-9) << b.name << " " << e.edge;
      EXPECT_NEAR(e.distance_m, b.front_distance_m + (e.rear_face ? b.length_m : 0.0), 1e-9);
    }
    const auto dist = estimate_distances(c, b.width_m, b.height_m, b.length_m);
    ASSERT_EQ(dist.size(), 12u);
    for (const auto& e : dist) {
      EXPECT_NEAR(e.distance_m, b.front_distance_m + (e.rear_face ? b.length_m : 0.0), 1e-9)
          << b.name << " " << e.edge;
    }
  }
}

TEST(SizeDistance, ClosedFormsByHand) {
  // A corner 1 m right, 0.5 m up, 2 m ahead: tan az = 1/2, tan el = 0.5 cos az / 2.
  const AzimuthElevation top{std::atan(0.5), std::atan(0.5 * std::cos(std::atan(0.5)) / 2.0)};
  const AzimuthElevation bottom{std::atan(0.5), std::atan(-0.25 * std::cos(std::atan(0.5)) / 2.0)};
  EXPECT_NEAR(height_from_angles(2.0, top, bottom), 0.75, 1e-15);
  EXPECT_NEAR(distance_from_height(0.75, top, bottom), 2.0, 1e-14);
  const AzimuthElevation left{std::atan(-0.25), 0.1};
  EXPECT_NEAR(width_from_angles(2.0, left, top), 1.5, 1e-15);
}

TEST(SizeDistance, NearEyeHeightLengthIsFlagged) {
  // Box 2's top edges are 0.2 m below a 1.2 m eye at 6-7 m: the length
  // equation divides by tan of a 30 mrad elevation.
  const SceneBox b = thesis_boxes()[1];
  const auto sizes = estimate_sizes(all_corners(b, 1.2), b.front_distance_m);
  int flagged = 0;
  for (const auto& e : sizes) {
    const bool top_length = e.edge == "*LT" || e.edge == "*RT";
    if (top_length) {
      EXPECT_TRUE(e.ill_conditioned) << e.edge;
      // A 1 mrad error moves it by decimetres.
      EXPECT_GT(e.sensitivity_m, 0.1) << e.edge;
    }
    flagged += e.ill_conditioned;
    if (e.kind == EdgeKind::kHeight || e.kind == EdgeKind::kWidth) {
      EXPECT_FALSE(e.ill_conditioned) << e.edge;
    }
  }
  EXPECT_GE(flagged, 2);
  // Box 1, well below the eye and near, is well-conditioned everywhere.
  const SceneBox b1 = thesis_boxes()[0];
  for (const auto& e : estimate_sizes(all_corners(b1, 1.2), b1.front_distance_m)) {
    EXPECT_FALSE(e.ill_conditioned) << e.edge;
  }
}

TEST(SizeDistance, SensitivityMatchesAPerturbation) {
  const SceneBox b = thesis_boxes()[0];
  BoxCorners c = all_corners(b, 1.2);
  const auto base = estimate_distances(c, b.width_m, b.height_m, b.length_m);
  // Perturb one angle of F*T by 1e-4 rad: the change is below the 4-angle RSS
  // sensitivity scaled to 1e-4, and of the same order.
  c.angles[kFRT]->azimuth += 1e-4;
  const auto moved = estimate_distances(c, b.width_m, b.height_m, b.length_m);
  for (size_t i = 0; i < base.size(); ++i) {
    if (base[i].edge != "F*T") continue;
    const double change = std::abs(moved[i].distance_m - base[i].distance_m);
    EXPECT_GT(change, 0.0);
    EXPECT_LE(change, base[i].sensitivity_m * 0.1 * 1.01);
    EXPECT_GE(change, base[i].sensitivity_m * 0.1 / 2.0);
  }
}

TEST(SizeDistance, OcclusionHidesTheFarCorners) {
  const auto scene = thesis_boxes();
  // Box 1, below the eye, centred: its rear bottom corners hide behind it.
  const auto seen = visible_corners(scene, 0, 1.2);
  EXPECT_TRUE(seen[kFLT] && seen[kFRT] && seen[kRLT] && seen[kRRT] && seen[kFLB] && seen[kFRB]);
  EXPECT_FALSE(seen[kRLB]);
  EXPECT_FALSE(seen[kRRB]);
  // Box 2, to the left: its left rear corners are hidden.
  const auto seen2 = visible_corners(scene, 1, 1.2);
  EXPECT_TRUE(seen2[kRRB] && seen2[kRRT] && seen2[kFRB]);
  EXPECT_FALSE(seen2[kRLB]);
}

TEST(SizeDistance, NoEdgeIsBadInput) {
  BoxCorners c;
  c.angles[kFLT] = AzimuthElevation{0.1, 0.1};
  c.angles[kRRB] = AzimuthElevation{0.2, -0.1};
  EXPECT_THROW(estimate_sizes(c, 2.0), InputError);
  EXPECT_THROW(estimate_distances(c, 1, 1, 1), InputError);
}

TEST(SizeDistance, ReadsCornerCsv) {
  const auto path = std::filesystem::temp_directory_path() / "size_distance_test_corners.csv";
  { std::ofstream(path) << "corner,azimuth_deg,elevation_deg\nFLT,-10,-20\nFLB,-10.5,-30\n"; }
  const BoxCorners c = read_corner_csv(path.string());
  ASSERT_TRUE(c.angles[kFLT] && c.angles[kFLB]);
  EXPECT_FALSE(c.angles[kFRT]);
  EXPECT_NEAR(c.angles[kFLB]->azimuth, -10.5 * kPi / 180, 1e-15);
  { std::ofstream(path) << "corner,azimuth_deg,elevation_deg\nFLT,95,-20\n"; }
  try {
    read_corner_csv(path.string());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "azimuth_deg");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dome
