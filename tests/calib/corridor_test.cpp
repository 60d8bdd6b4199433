// Tests of the corridor scene and its renderer (calib/corridor.h,
// calib/corridor_render.h) against hand-computed geometry.
#include "calib/corridor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "calib/corridor_render.h"
#include "projection/core/error.h"
#include "projection/cube_faces.h"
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

// The faces are SPEC §7's (projection/cube_faces.h): with one ray per
// texel, every texel is what the ray through its centre hits, and the faces
// look where their names say: ahead at the black far wall, down and ahead
// at the wheelchair's footrest (the bottom face's top rows look forward, -z).
TEST(CorridorRender, CubeFacesSampleTheirTexelCentresAlongSpecTable) {
  const CorridorScene s = make_corridor_scene();
  CorridorRenderOptions one_ray;
  one_ray.supersampling = 1;
  const int n = 8;
  const std::map<Face, cv::Mat> faces = render_corridor_cube_faces(s, n, one_ray);
  ASSERT_EQ(faces.size(), 6u);
  for (const auto& [face, image] : faces) {
    ASSERT_EQ(image.type(), CV_8U);
    ASSERT_EQ(image.size(), cv::Size(n, n));
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const CorridorHit hit = trace_corridor(s, direction_from_face(face, i + 0.5, j + 0.5, n), one_ray);
        EXPECT_EQ(image.at<uchar>(j, i), static_cast<int>(std::lround(255.0 * hit.intensity)))
            << face_name(face) << " " << i << " " << j;
      }
    }
  }
  EXPECT_EQ(faces.at(Face::kFront).at<uchar>(n / 2, n / 2), 0);       // the far end wall
  EXPECT_EQ(faces.at(Face::kBottom).at<uchar>(1, n / 2 - 1), 102);    // the footrest, 0.4 x 255
  EXPECT_EQ(faces.at(Face::kBottom).at<uchar>(n - 2, n / 2 - 1), 0);  // the floor behind the camera
  EXPECT_THROW(render_corridor_cube_faces(s, 0, one_ray), InputError);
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
