// The CPU world renderer (apps/render): closed-form geometry, determinism
// (frames hashed), and agreement with the SPEC §5 corridor generator
// (calib/corridor_render.h) on where the marks are.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "apps/render/cpu_renderer.h"
#include "apps/render/scene_worlds.h"
#include "apps/render/sim_scene.h"
#include "calib/corridor.h"
#include "calib/corridor_render.h"
#include "calib/mark_extraction.h"
#include "projection/stitcher.h"
#include "projection/view_map.h"
#include "projection/warp_table.h"
#include "sim2d/world.h"
#include "tests/apps/image_hash_util.h"

namespace dome::render {
namespace {

// One wall across the view, 3 m ahead, 2 m high; no ceiling; no chair.
Scene wall_scene() {
  Scene s;
  s.min = {-5, -20};
  s.max = {20, 20};
  s.ceiling_m = 0;
  Wall w;
  w.a = {3, -20};
  w.b = {3, 20};
  w.height_m = 2.0;
  w.colour = rgb(200, 0, 0);
  w.pattern = WallPattern::kPlain;
  s.walls.push_back(w);
  s.floor_tiles = false;
  s.floor_colour = rgb(0, 200, 0);
  return s;
}

RenderOptions bare(int n) {
  RenderOptions o;
  o.face_px = n;
  o.chair.visible = false;
  return o;
}

TEST(CpuRenderer, WallEdgesLandOnTheRowsOfTheClosedForm) {
  const int n = 512;
  CpuRenderer r(wall_scene(), bare(n));
  dome::CubeFaces faces(n, CV_8UC3);
  r.render({0, 0, 0, 1.2}, &faces);
  const cv::Mat front = faces.face(dome::Face::kFront);
  // Column n/2 looks along a = 1/n (L = sqrt(1 + a^2)); a row j looks at slope
  // b_j / L with b_j = 1 - (2j + 1)/n. Top edge slope (2 - 1.2)/3, bottom -1.2/3.
  const double a = 1.0 / n, len = std::sqrt(1 + a * a);
  const double j_top = (1 - (0.8 / 3) * len) * n / 2 - 0.5;  // first wall row: ceil
  const double j_bot = (1 + (1.2 / 3) * len) * n / 2 - 0.5;  // last wall row: floor
  const int top = static_cast<int>(std::ceil(j_top)), bot = static_cast<int>(std::floor(j_bot));
  auto px = [&](int j) { return front.at<cv::Vec3b>(j, n / 2); };
  EXPECT_EQ(px(top - 1), cv::Vec3b(235, 190, 150));  // sky (BGR)
  EXPECT_EQ(px(top), cv::Vec3b(0, 0, 200));          // wall
  EXPECT_EQ(px(bot), cv::Vec3b(0, 0, 200));
  EXPECT_EQ(px(bot + 1), cv::Vec3b(0, 200, 0));  // floor
}

TEST(CpuRenderer, FloorMarkAppearsWhereThePinholeModelPutsIt) {
  const int n = 512;
  Scene s = wall_scene();
  s.walls.clear();
  FlatShape mark;
  mark.polygon = oriented_rect({2.0, 0.0}, {1, 0}, 0.1, 0.1);
  mark.colour = rgb(255, 255, 255);
  s.floor_marks.push_back(mark);
  s.floor_colour = rgb(0, 0, 0);
  s.floor_outside = rgb(0, 0, 0);
  s.sky_colour = rgb(0, 0, 0);
  s.texel_m = 0.005;
  CpuRenderer r(s, bare(n));
  dome::CubeFaces faces(n, CV_8UC3);
  r.render({0, 0, 0, 1.2}, &faces);
  cv::Mat grey;
  cv::cvtColor(faces.face(dome::Face::kFront), grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey > 128, true);
  ASSERT_GT(m.m00, 10);
  // Continuous face coordinates of the mark's centre (2, 0) from (0, 0, 1.2):
  // direction (0, -1.2, -2) -> x = n/2, y = (1 + 0.6) n / 2.
  EXPECT_NEAR(m.m10 / m.m00 + 0.5, n / 2.0, 0.5);
  EXPECT_NEAR(m.m01 / m.m00 + 0.5, 1.6 * n / 2, 0.5);
}

TEST(CpuRenderer, FramesAreDeterministicAcrossThreadsAndInstances) {
  const sim::World world = sim::builtin_world("track");
  const Scene scene = scene_from_world(world);
  RenderOptions serial;
  serial.face_px = 128;
  serial.threads = 1;
  serial.cue_arrow.visible = true;
  RenderOptions parallel = serial;
  parallel.threads = 0;
  CpuRenderer a(scene, serial), b(scene, parallel);
  dome::CubeFaces fa(128, CV_8UC3), fb(128, CV_8UC3);
  const EyePose pose{world.start().x, world.start().y, world.start().heading + 0.3, 1.2};
  a.render(pose, &fa);
  b.render(pose, &fb);
  const std::uint64_t h = test::image_hash(fa.atlas());
  EXPECT_EQ(h, test::image_hash(fb.atlas()));
  a.render(pose, &fa);  // again: no state carried between frames
  EXPECT_EQ(h, test::image_hash(fa.atlas()));
  EyePose moved = pose;
  moved.x_m += 0.05;
  a.render(moved, &fa);
  EXPECT_NE(h, test::image_hash(fa.atlas()));
}

TEST(CpuRenderer, ChairPartsFillTheBottomOfTheBottomFace) {
  Scene s = wall_scene();
  RenderOptions o;
  o.face_px = 128;
  CpuRenderer r(s, o);
  dome::CubeFaces faces(128, CV_8UC3);
  r.render({0, 0, 0, 1.2}, &faces);
  const cv::Mat bottom = faces.face(dome::Face::kBottom);
  // The bottom face's up is -z (ahead). The footrest's top (0.12 m high,
  // 0.40-0.60 m ahead) seen 0.5 m ahead: b = 0.5 / (1.2 - 0.12), row
  // (1 - b) n/2 - 0.5 = 34 on the centre column; straight down (row 64) is
  // the floor between the feet and the eye... which the footrest does not cover.
  const cv::Vec3b c = bottom.at<cv::Vec3b>(34, 64);
  EXPECT_NE(c, cv::Vec3b(0, 200, 0));
  EXPECT_LT(std::abs(c[0] - c[2]), 30);  // grey, not the green floor
  EXPECT_EQ(bottom.at<cv::Vec3b>(64, 64), cv::Vec3b(0, 200, 0));
}

// SPEC §5: a corridor frame from this renderer, stitched with the project's
// stitcher, puts every well-resolved mark within 1 px of where the corridor
// generator (which traces the same scene ray by ray, calib/corridor_render.h)
// says it is. Both sides use one definition of a mark's position: the
// generator's truth is the coverage-weighted centroid of its 4 x 4
// supersampled rays, so marks are extracted from our frame with
// intensity-weighted centroids (the bilinear stitch spreads a mark's edge
// over partly lit pixels; counting those as whole pixels, as the binary
// centroid does, biases small marks by up to a pixel).
struct CorridorAgreement {
  int compared = 0, within = 0;
  double worst = 0;
};

CorridorAgreement corridor_agreement(int face_px, const dome::CorridorScene& cs,
                                     const dome::SweetSpotViewMap& view, const dome::CorridorImage& truth) {
  RenderOptions o;
  o.face_px = face_px;
  o.faces = {true, true, true, false, true, true};
  o.chair.boxes = corridor_chair(cs);
  CpuRenderer r(corridor_scene(cs), o);
  dome::CubeFaces faces(face_px, CV_8UC3);
  r.render(corridor_camera(cs), &faces);
  const dome::Stitcher stitcher(dome::WarpTable::build(view, face_px));
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  dome::MarkExtractionOptions eo;
  eo.intensity_weighted = true;
  const dome::MarkExtraction found = dome::extract_marks(frame, eo);
  CorridorAgreement a;
  for (const dome::MarkTruth& t : truth.truth) {
    // Well resolved and whole: 15 px^2 or more, and away from the frame's
    // and circle's edges (where extraction drops cut marks).
    if (t.coverage_px < 15 || t.min_px.x() < 4 || t.min_px.y() < 4 || t.max_px.x() > 1020 ||
        t.max_px.y() > 700)
      continue;
    const Eigen::Vector2d c(512, 512);
    if ((t.max_px - c).norm() > 500 || (t.min_px - c).norm() > 500) continue;
    double best = 1e9;
    for (const auto& m : found.marks) best = std::min(best, (m.centroid_px - t.centroid_px).norm());
    ++a.compared;
    if (best < 1.0) ++a.within;
    a.worst = std::max(a.worst, std::min(best, 99.0));
  }
  return a;
}

TEST(CpuRenderer, CorridorFrameAgreesWithTheCorridorGeneratorWithinOnePixel) {
  const dome::CorridorScene cs = dome::make_corridor_scene();
  const dome::SweetSpotViewMap view(dome::FrameGeometry{}, dome::SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const dome::CorridorImage truth = dome::render_corridor_frame(cs, view, dome::CorridorRenderOptions{});
  // Measured: worst 0.96 px with 512^2 faces (a face texel spans about 1.3
  // frame pixels at the centre, and the renderer samples each texel once),
  // 0.46 px with 1024^2 faces.
  for (int face_px : {512, 1024}) {
    const CorridorAgreement a = corridor_agreement(face_px, cs, view, truth);
    RecordProperty("worst_px_faces_" + std::to_string(face_px), std::to_string(a.worst));
    EXPECT_GE(a.compared, 15) << face_px;
    EXPECT_EQ(a.within, a.compared) << face_px << " faces: worst " << a.worst << " px";
  }
}

}  // namespace
}  // namespace dome::render
