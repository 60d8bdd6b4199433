// Tests of the corridor scene and its renderer (calib/corridor.h,
// calib/corridor_render.h) against hand-computed geometry.
#include "calib/corridor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calib/corridor_render.h"
#include "projection/ideal_lens.h"
#include "projection/view_map.h"

namespace dome {
namespace {

TEST(CorridorScene, MarksSitOnTheirLinesEvery1p5m) {
  const CorridorScene s = make_corridor_scene();
  ASSERT_EQ(s.marks_per_line, 8);  // (12.064 - 0.05 - 1.4) / 1.5 = 7.08 -> 8 marks
  ASSERT_EQ(s.marks.size(), 64u);
  EXPECT_DOUBLE_EQ(s.camera_m.y(), 1.2);
  EXPECT_DOUBLE_EQ(s.camera_m.z(), -2.0);
  for (const CorridorMark& m : s.marks) {
    EXPECT_EQ(m.id, static_cast<int>(m.line) * 8 + m.index_along);
    EXPECT_NEAR(-m.centre_m.z(), 1.4 + 1.5 * m.index_along, 1e-12);
    EXPECT_GE(-m.centre_m.z(), 0.05);
    EXPECT_LE(-m.centre_m.z(), 12.064 - 0.05);
  }
  const CorridorMark& fl = s.marks[0];
  EXPECT_EQ(fl.line, MarkLine::kFloorLeft);
  EXPECT_DOUBLE_EQ(fl.centre_m.x(), -1.532);
  EXPECT_DOUBLE_EQ(fl.centre_m.y(), 0.0);
  const CorridorMark& wr = s.marks[7 * 8 + 2];
  EXPECT_DOUBLE_EQ(wr.centre_m.x(), 1.532);
  EXPECT_DOUBLE_EQ(wr.centre_m.y(), 1.2);
  EXPECT_NEAR(s.camera_from_mark(wr).z(), -(1.4 + 3.0 - 2.0), 1e-12);
  CorridorOptions o;
  o.eye_height_m = 1.35;
  EXPECT_DOUBLE_EQ(make_corridor_scene(o).camera_m.y(), 1.35);
}

TEST(CorridorScene, RejectsImpossibleOptions) {
  CorridorOptions o;
  o.eye_height_m = 4.0;
  EXPECT_THROW(make_corridor_scene(o), std::exception);
  o = {};
  o.length_m = -1;
  EXPECT_THROW(make_corridor_scene(o), std::exception);
}

TEST(CorridorRender, TraceHitsMarksWheelchairAndWalls) {
  const CorridorScene s = make_corridor_scene();
  const CorridorRenderOptions r;
  for (const CorridorMark& m : s.marks) {
    if (m.broken) continue;
    const Eigen::Vector3d v = s.camera_from_mark(m);
    if (v.z() > 0) continue;  // behind the camera: still on the surface, but check only ahead
    const CorridorHit h = trace_corridor(s, v, r);
    if (h.chair) continue;
    EXPECT_EQ(h.mark, m.id) << to_string(m.line) << " " << m.index_along;
  }
  // Straight down at the floor just ahead of the camera: the footrest.
  EXPECT_TRUE(trace_corridor(s, {0.0, -1.0, -0.7}, r).chair);
  // Straight ahead at the far end wall: black, no mark.
  const CorridorHit far = trace_corridor(s, {0.0, 0.0, -1.0}, r);
  EXPECT_EQ(far.mark, -1);
  EXPECT_FALSE(far.chair);
  EXPECT_EQ(far.intensity, 0.0);
}

TEST(CorridorRender, CubeFaceRaysFollowSpecTable) {
  // Face centres look along f; the top-left corner is f - r + u.
  EXPECT_TRUE(cube_face_ray("front", 256, 256, 512).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(cube_face_ray("right", 0, 0, 512).isApprox(Eigen::Vector3d(1, 1, -1)));
  EXPECT_TRUE(cube_face_ray("top", 512, 512, 512).isApprox(Eigen::Vector3d(1, 1, -1)));
  EXPECT_TRUE(cube_face_ray("bottom", 0, 512, 512).isApprox(Eigen::Vector3d(-1, -1, 1)));
  EXPECT_THROW(cube_face_ray("side", 0, 0, 8), std::exception);
}

TEST(CorridorRender, TruthCentroidIsWhereTheMarkIsDrawn) {
  // Reference frame rendered straight from the rays: each mark's truth
  // centroid lies within a fraction of its size of its centre's ideal pixel.
  const CorridorScene s = make_corridor_scene();
  const FrameGeometry f;
  const SweetSpotViewMap vm(f, {});
  CorridorRenderOptions r;
  r.supersampling = 2;
  const CorridorImage img = render_corridor_frame(s, vm, r);
  int checked = 0;
  for (const MarkTruth& t : img.truth) {
    const CorridorMark& m = s.marks[static_cast<size_t>(t.id)];
    const Eigen::Vector2d p = pixel_from_ray(f, s.camera_from_mark(m));
    const double size_px = std::sqrt(t.coverage_px);
    if (m.broken || size_px < 2) continue;
    // A mark folded over a wall/floor or wall/ceiling edge has two halves
    // foreshortened differently, so its centroid moves towards the less
    // foreshortened one: up to half its size off the edge's image (measured
    // 0.40 of its size for the far floor-edge marks at 1.4 m), where a flat
    // mark's stays within a quarter.
    const bool folded = static_cast<int>(m.line) <= static_cast<int>(MarkLine::kCeilingRight);
    EXPECT_LT((p - t.centroid_px).norm(), (folded ? 0.5 : 0.25) * size_px + 0.3) << m.id;
    ++checked;
  }
  EXPECT_GT(checked, 30);
  std::printf("visible marks in the reference frame: %zu\n", img.truth.size());
}

}  // namespace
}  // namespace dome
