// Cube faces (SPEC §7): the axes table, the half-texel convention, the
// seamless ring and the folder loader's validation.
#include "projection/cube_faces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "projection/core/error.h"
#include "projection/test_faces.h"

namespace dome {
namespace {

TEST(CubeFaces, AxesFollowSpecTable) {
  // r x u = -f for every face, as for an OpenGL camera (SPEC §7).
  for (Face f : kAllFaces) {
    const FaceAxes& a = face_axes(f);
    EXPECT_TRUE(a.right.cross(a.up).isApprox(-a.forward)) << face_name(f);
  }
  EXPECT_EQ(face_axes(Face::kFront).forward, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(face_axes(Face::kRight).right, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(face_axes(Face::kLeft).right, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(face_axes(Face::kBack).right, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(face_axes(Face::kTop).up, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(face_axes(Face::kBottom).up, Eigen::Vector3d(0, 0, -1));
}

TEST(CubeFaces, HalfTexelConvention) {
  // Texel (i, j) of an n-face has its centre at (i + 0.5, j + 0.5): texel 0
  // of a 4-texel face looks 3/4 of the way to the left edge, and the face is
  // symmetric: texels 0 and 3 mirror each other.
  const int n = 4;
  const Eigen::Vector3d d00 = direction_from_face(Face::kFront, 0.5, 0.5, n);
  EXPECT_TRUE(d00.isApprox(Eigen::Vector3d(-0.75, 0.75, -1)));
  const Eigen::Vector3d d33 = direction_from_face(Face::kFront, 3.5, 3.5, n);
  EXPECT_TRUE(d33.isApprox(Eigen::Vector3d(0.75, -0.75, -1)));
  // The face's corners (continuous 0 and n) are the cube's edges at 45 deg.
  EXPECT_TRUE(direction_from_face(Face::kRight, 0, 0, n).isApprox(Eigen::Vector3d(1, 1, -1)));
  // Forward of each face lands at the face's centre.
  for (Face f : kAllFaces) {
    const FaceCoordinates c = face_from_direction(face_axes(f).forward, 512);
    EXPECT_EQ(c.face, f);
    EXPECT_DOUBLE_EQ(c.x, 256.0);
    EXPECT_DOUBLE_EQ(c.y, 256.0);
  }
}

TEST(CubeFaces, UprightPictures) {
  // Looking up and a little forward lands on the top face below its centre
  // (top's up is +z, towards the viewer's back, so forward is down in the
  // picture; SPEC §7).
  const FaceCoordinates t = face_from_direction({0, 1, -0.5}, 100);
  EXPECT_EQ(t.face, Face::kTop);
  EXPECT_DOUBLE_EQ(t.x, 50.0);
  EXPECT_DOUBLE_EQ(t.y, 75.0);
  // Looking right and a little up lands on the right face above its centre.
  const FaceCoordinates r = face_from_direction({1, 0.5, 0}, 100);
  EXPECT_EQ(r.face, Face::kRight);
  EXPECT_DOUBLE_EQ(r.y, 25.0);
  // Looking down and forward: bottom face, top half (bottom's up is -z).
  const FaceCoordinates b = face_from_direction({0, -1, -0.5}, 100);
  EXPECT_EQ(b.face, Face::kBottom);
  EXPECT_DOUBLE_EQ(b.y, 25.0);
}

TEST(CubeFaces, FaceFromDirectionInvertsDirectionFromFace) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  const int n = 300;
  for (Face f : kAllFaces) {
    for (int k = 0; k < 200; ++k) {
      const double x = u(rng) * n, y = u(rng) * n;
      const FaceCoordinates c = face_from_direction(direction_from_face(f, x, y, n) * 3.7, n);
      ASSERT_EQ(c.face, f);
      EXPECT_NEAR(c.x, x, 1e-9);
      EXPECT_NEAR(c.y, y, 1e-9);
    }
  }
}

TEST(CubeFaces, RingHoldsTheNeighboursSampleOfItsOwnDirection) {
  // The smooth pattern evaluated exactly at each ring texel's own direction
  // must match what refresh_borders interpolated from the neighbour: within
  // the rounding of the faces (0.5) and of the ring (0.5), plus a bilinear
  // error of a smooth function far below a level.
  const int n = 64;
  CubeFaces faces = smooth_faces(n);
  faces.refresh_borders(cv::Scalar::all(0));
  int checked = 0;
  double worst = 0;
  for (Face f : kAllFaces) {
    const cv::Point o = CubeFaces::origin(f, n);
    for (int b = 0; b < n; ++b) {  // the corners of the ring are a cube corner: checked below
      const int ring[4][2] = {{b, -1}, {b, n}, {-1, b}, {n, b}};
      for (const auto& r : ring) {
        const cv::Vec3d want = smooth_value(direction_from_face(f, r[0] + 0.5, r[1] + 0.5, n));
        const cv::Vec3b got = faces.atlas().at<cv::Vec3b>(o.y + r[1], o.x + r[0]);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(got[k] - want[k]));
        ++checked;
      }
    }
    // A corner of the ring looks past a cube corner; it must still be close.
    const cv::Vec3d want = smooth_value(direction_from_face(f, -0.5, -0.5, n));
    const cv::Vec3b got = faces.atlas().at<cv::Vec3b>(o.y - 1, o.x - 1);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 3.0) << face_name(f);
  }
  EXPECT_EQ(checked, 6 * 4 * n);
  EXPECT_LE(worst, 1.0);
}

TEST(CubeFaces, MissingFacesAreBackground) {
  CubeFaces faces(8, CV_8UC3);
  faces.set(Face::kFront, cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30)));
  faces.refresh_borders(cv::Scalar(1, 2, 3));
  EXPECT_EQ(faces.count(), 1);
  EXPECT_EQ(faces.face(Face::kBack).at<cv::Vec3b>(4, 4), cv::Vec3b(1, 2, 3));
  // The front's ring towards a missing neighbour is background too.
  const cv::Point o = CubeFaces::origin(Face::kFront, 8);
  EXPECT_EQ(faces.atlas().at<cv::Vec3b>(o.y + 4, o.x - 1), cv::Vec3b(1, 2, 3));
}

TEST(CubeFaces, SetConvertsDepthAndChannels) {
  CubeFaces faces(4, CV_16UC4);
  faces.set(Face::kTop, cv::Mat(4, 4, CV_8UC1, cv::Scalar(100)));
  using Texel = cv::Vec<uint16_t, 4>;
  EXPECT_EQ(faces.face(Face::kTop).at<Texel>(1, 1), Texel(25700, 25700, 25700, 65535));
  EXPECT_THROW(faces.set(Face::kTop, cv::Mat(4, 5, CV_8UC3)), InputError);
  EXPECT_THROW(faces.set(Face::kTop, cv::Mat(4, 4, CV_32FC3)), InputError);
  EXPECT_THROW(CubeFaces(0, CV_8UC3), InputError);
  EXPECT_THROW(CubeFaces(4, CV_32FC3), InputError);
}

class LoadFaces : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("dome_faces_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& name, const cv::Mat& m) {
    ASSERT_TRUE(cv::imwrite((dir_ / name).string(), m));
  }
  std::string error() {
    try {
      load_cube_faces(dir_.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(LoadFaces, ReadsSubsetsAndMixedChannels) {
  write("front.png", cv::Mat(16, 16, CV_8UC3, cv::Scalar(1, 2, 3)));
  write("top.png", cv::Mat(16, 16, CV_8UC4, cv::Scalar(4, 5, 6, 7)));
  std::ofstream(dir_ / "README.txt") << "not a face";
  const CubeFaces f = load_cube_faces(dir_.string());
  EXPECT_EQ(f.face_px(), 16);
  EXPECT_EQ(f.type(), CV_8UC4);
  EXPECT_TRUE(f.has(Face::kFront));
  EXPECT_TRUE(f.has(Face::kTop));
  EXPECT_FALSE(f.has(Face::kLeft));
  EXPECT_EQ(f.face(Face::kFront).at<cv::Vec4b>(0, 0), cv::Vec4b(1, 2, 3, 255));
  EXPECT_EQ(f.face(Face::kTop).at<cv::Vec4b>(0, 0), cv::Vec4b(4, 5, 6, 7));
}

TEST_F(LoadFaces, RejectsBadFolders) {
  EXPECT_NE(error().find("no face images"), std::string::npos);
  write("front.png", cv::Mat(16, 8, CV_8UC3));
  EXPECT_NE(error().find("front.png: face is 8 x 16"), std::string::npos) << error();
  write("front.png", cv::Mat(16, 16, CV_8UC3));
  write("left.png", cv::Mat(32, 32, CV_8UC3));
  EXPECT_NE(error().find("same size"), std::string::npos) << error();
  write("left.png", cv::Mat(16, 16, CV_8UC3));
  write("Sideways.png", cv::Mat(16, 16, CV_8UC3));
  EXPECT_NE(error().find("Sideways.png: unknown face name 'Sideways'"), std::string::npos) << error();
  std::filesystem::remove(dir_ / "Sideways.png");
  std::ofstream(dir_ / "top.png") << "this is text, not a PNG";
  EXPECT_NE(error().find("top.png:image: not an image that OpenCV can read"), std::string::npos) << error();
  std::filesystem::remove(dir_ / "top.png");
  EXPECT_EQ(error(), "");
  EXPECT_THROW(load_cube_faces((dir_ / "nowhere").string()), InputError);
}

}  // namespace
}  // namespace dome
