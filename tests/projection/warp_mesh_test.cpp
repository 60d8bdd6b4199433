// Warp-mesh and float-map exports: written, read back and stitched through,
// they give the frame the original geometry gives (within one grey level).
#include "projection/warp_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "projection/angles.h"
#include "projection/core/error.h"
#include "projection/stitcher.h"
#include "projection/test_faces.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

struct Tmp {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("dome_mesh_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  Tmp() { std::filesystem::create_directories(dir); }
  ~Tmp() { std::filesystem::remove_all(dir); }
  std::string file(const std::string& n) const { return (dir / n).string(); }
};

TEST(WarpMesh, RoundTripGivesTheSameFrameWithinOneGreyLevel) {
  const Tmp tmp;
  const FrameGeometry frame;
  const SweetSpotViewMap view(frame, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  write_warp_mesh(tmp.file("mesh.txt"), make_warp_mesh(view, 4));
  const WarpMeshViewMap back(frame, read_warp_mesh(tmp.file("mesh.txt")), tmp.file("mesh.txt"));

  CubeFaces faces = smooth_faces(512);
  cv::Mat direct, through_mesh;
  Stitcher(WarpTable::build(view, 512)).stitch(faces, direct);
  Stitcher(WarpTable::build(back, 512)).stitch(faces, through_mesh);
  size_t compared = 0, drawn = 0;
  int worst = 0;
  for (int y = 0; y < 768; ++y) {
    for (int x = 0; x < 1024; ++x) {
      const auto a = view.view_from_pixel({x + 0.5, y + 0.5});
      drawn += a.has_value();
      // The mesh leaves out cells touching a node outside the circle (and
      // views beyond 90 degrees, which a fisheye texture cannot hold).
      if (!a || !back.view_from_pixel({x + 0.5, y + 0.5})) continue;
      const cv::Vec3b p = direct.at<cv::Vec3b>(y, x), q = through_mesh.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(p[k]) - int(q[k])));
      ++compared;
    }
  }
  EXPECT_GT(static_cast<double>(compared), 0.98 * static_cast<double>(drawn));
  EXPECT_LE(worst, 1);
}

TEST(WarpMesh, FileFormat) {
  const Tmp tmp;
  const FrameGeometry frame;
  const SweetSpotViewMap view(frame, SweetSpotSettings{});
  const WarpMesh m = make_warp_mesh(view, 256);
  EXPECT_EQ(m.nx, 5);
  EXPECT_EQ(m.ny, 4);
  // Bottom row first, x from -aspect to +aspect, y from -1 up to 1.
  EXPECT_DOUBLE_EQ(m.at(0, 0).x, -4.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.at(0, 0).y, -1.0);
  EXPECT_DOUBLE_EQ(m.at(4, 3).x, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.at(4, 3).y, 1.0);
  // The node at the circle's centre (512, 512) -> row 1 from the bottom
  // (y px 512), column 2: straight ahead, the fisheye texture's centre.
  EXPECT_NEAR(m.at(2, 1).u, 0.5, 1e-12);
  EXPECT_NEAR(m.at(2, 1).v, 0.5, 1e-12);
  EXPECT_EQ(m.at(2, 1).i, 1.0);
  EXPECT_EQ(m.at(0, 3).i, 0.0);  // top-left corner: outside the circle
  // Top centre (512, 0): straight up, v = 1 (v up).
  EXPECT_NEAR(m.at(2, 3).v, 1.0, 1e-12);

  std::ofstream(tmp.file("bad.txt")) << "2\n2 2\n0 0 0 0 1\n0 0 0 x 1\n";
  try {
    read_warp_mesh(tmp.file("bad.txt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:4: x y u v i: not a finite number: 'x'"), std::string::npos)
        << e.what();
  }
  std::ofstream(tmp.file("short.txt")) << "2\n3 2\n0 0 0 0 1\n";
  EXPECT_THROW(read_warp_mesh(tmp.file("short.txt")), InputError);
  std::ofstream(tmp.file("polar.txt")) << "1\n3 2\n";
  EXPECT_THROW(read_warp_mesh(tmp.file("polar.txt")), InputError);
}

TEST(FloatMaps, AreTheInverseSweetSpotMap) {
  const Tmp tmp;
  const FrameGeometry frame;
  const SweetSpotSettings s{0.43, -0.28, 0, -0.6};
  const SweetSpotViewMap view(frame, s);
  write_float_maps(tmp.file("maps.npy"), view);
  const cv::Mat m = read_float_maps(tmp.file("maps.npy"));
  ASSERT_EQ(m.rows, 768);
  ASSERT_EQ(m.cols, 1024);
  const SweetSpotMap map(frame, s);
  double worst = 0;
  for (int y = 0; y < 768; y += 5) {
    for (int x = 0; x < 1024; x += 5) {
      const MappedPixel p = map.reference_from_frame({x + 0.5, y + 0.5});
      const cv::Vec2f v = m.at<cv::Vec2f>(y, x);
      ASSERT_EQ(p.visible, !std::isnan(v[0])) << x << "," << y;
      if (p.visible) worst = std::max({worst, std::abs(v[0] - p.pixel.x()), std::abs(v[1] - p.pixel.y())});
    }
  }
  EXPECT_LT(worst, 1e-3);  // float32
}

// A .npy file of the given shape text and `floats` values (all 0.5).
std::string npy(const std::string& shape, int floats) {
  const std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + shape + "), }\n";
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  const float v = 0.5f;
  for (int k = 0; k < floats; ++k) out.append(reinterpret_cast<const char*>(&v), sizeof v);
  return out;
}

TEST(FloatMaps, AShapeBeyondIntIsRefusedNotWrapped) {
  // Found beside the fuzz harnesses (issue 20): sscanf's %d kept the low 32
  // bits of 4294967297, so this header read as a 1 x 1 map.
  const Tmp tmp;
  const std::string path = tmp.file("maps.npy");
  std::ofstream(path, std::ios::binary) << npy("1, 1, 2", 2);
  EXPECT_EQ(read_float_maps(path).size(), cv::Size(1, 1));
  for (const std::string shape :
       {"4294967297, 4294967297, 2", "1, 1, 4294967298", "1, 1", "1 1 2", "x, 1, 2"}) {
    std::ofstream(path, std::ios::binary) << npy(shape, 2);
    EXPECT_EQ(test::error_of([&] { read_float_maps(path); }),
              path + ": expected float32 maps of shape (height, width, 2)")
        << shape;
  }
}

}  // namespace
}  // namespace dome
