// Corner angles through the pipeline (SPEC §8 (b)) and the subject session:
// exact mode with a known lens reproduces the box sizes; SPIClops mode with
// the same defective lens does not; the ideal lens at geometric settings is
// exact; exact_error_rad is judged by the truth when it is known.
#include "optimise/corner_pipeline.h"

#include <gtest/gtest.h>

#include <memory>

#include "optimise/mount_positions.h"
#include "optimise/size_distance.h"
#include "optimise/subject_session.h"
#include "tests/optimise/test_lens_util.h"

namespace dome {
namespace {

struct Seat {
  DomeProfile profile;
  LensPose pose;
  Eigen::Vector3d eye;
  double level = 1.2;
  Seat() {
    pose = lens_pose_from_mount(profile, 0.40, 0.05, 4.0);
    eye = subject_eye(profile, level, pose, 0.30);
  }
};

SizeTables tables_for(const Drawing& drawing, const ObservationModel& judge, const std::string& mode, double level) {
  SizeTables t;
  const auto scene = thesis_boxes();
  for (size_t i = 0; i < scene.size(); ++i) {
    EXPECT_TRUE(add_box_rows(&t, scene[i], mode, simulate_corner_angles(scene, i, level, drawing, judge)));
  }
  return t;
}

double worst(const SizeTables& t) {
  double w = 0.0;
  for (const auto* rows : {&t.sizes, &t.distances}) {
    for (const auto& r : *rows) w = std::max(w, std::abs(r.error_m()));
  }
  return w;
}

TEST(CornerPipeline, ExactModeWithTheTrueLensIsExact) {
  const Seat s;
  const auto lens = std::make_shared<test::DefectiveLens>(0.93, -0.03, 0.0175);
  const ExactViewMap exact(lens, s.pose, s.eye, s.profile);
  const ObservationModel judge(s.profile, *lens, s.pose, s.eye);
  const SizeTables t = tables_for(exact_drawing(exact), judge, "exact", s.level);
  EXPECT_GE(t.sizes.size(), 10u);
  EXPECT_GE(t.distances.size(), 10u);
  EXPECT_LT(worst(t), 1e-6);

  // The same lens drawn by SPIClops at the geometric settings: centimetres off.
  const SizeTables g = tables_for(spiclops_drawing(FrameGeometry{}, geometric_settings(s.profile, s.eye, s.pose)),
                                  judge, "geometric", s.level);
  EXPECT_GT(worst(g), 0.02);
}

TEST(CornerPipeline, IdealLensAtGeometricSettingsIsExact) {
  Seat s;
  s.pose.pitch_rad = 0.0;
  const IdealLensModel lens{FrameGeometry{}};
  const ObservationModel judge(s.profile, lens, s.pose, s.eye);
  const SizeTables t = tables_for(spiclops_drawing(FrameGeometry{}, geometric_settings(s.profile, s.eye, s.pose)),
                                  judge, "geometric", s.level);
  EXPECT_LT(worst(t), 1e-9);
  const std::string csv = size_rows_csv(t.sizes);
  EXPECT_EQ(csv.rfind("box,mode,edge,kind,face,", 0), 0u);
  EXPECT_NE(size_rows_text(t.distances, "Table 4.2").find("F*T"), std::string::npos);
}

TEST(SubjectSession, ExactErrorIsJudgedByTheTruth) {
  const Seat s;
  SubjectInputs in;
  in.lens = std::make_shared<test::DefectiveLens>(0.93, -0.03, 0.0175);
  in.pose = s.pose;
  in.eye_level_m = s.level;
  // The truth differs from the model by a little (a calibration's error).
  in.true_lens = std::make_shared<test::DefectiveLens>(0.9305, -0.0298, 0.0177);
  in.true_pose = s.pose;
  in.true_pose->position_m.y() += 0.001;
  const SubjectReport r = run_subject(in);
  ASSERT_TRUE(r.truth_known);
  EXPECT_LT(r.exact_model.mean_error_rad, 1e-9);  // the model judging itself
  EXPECT_GT(r.exact_judged.mean_error_rad, 1e-5);  // the truth sees the calibration error
  EXPECT_EQ(r.exact_error_rad(), r.exact_judged.mean_error_rad);
  EXPECT_LT(r.exact_judged.mean_error_rad, 0.1 * r.optimised_judged.mean_error_rad);
  EXPECT_LT(r.result.optimum_rounded.mean_error_rad, r.result.at_geometric.mean_error_rad);

  // Exact mode through the pipeline, judged by that truth: sizes within 1 cm
  // except where flagged.
  const SizeTables t = subject_size_tables(in, r, SizeOptions{});
  int exact_rows = 0;
  for (const auto* rows : {&t.sizes, &t.distances}) {
    for (const auto& row : *rows) {
      if (row.mode != "exact") continue;
      ++exact_rows;
      if (!row.estimate.ill_conditioned) {
        EXPECT_LT(std::abs(row.error_m()), 0.01) << row.box << " " << row.estimate.edge;
      }
    }
  }
  EXPECT_GT(exact_rows, 20);
}

}  // namespace
}  // namespace dome
