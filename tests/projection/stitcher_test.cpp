// The stitcher against direction-coded faces (every texel encodes its own
// view direction): each output pixel must decode to the inverse sweet-spot
// map's direction within direction_code_bound, for 24 settings including
// eye and lens far off centre; background where the map has none or a face
// is missing; no seam at face edges; swapped faces are caught.
#include "projection/stitcher.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "projection/angles.h"
#include "projection/core/error.h"
#include "projection/direction_code.h"
#include "projection/test_faces.h"
#include "tests/projection/stitch_check.h"

namespace dome {

// What ctest lists for a case: "GetParam() = 0.43,-0.28,0,-0.6".
void PrintTo(const SweetSpotSettings& s, std::ostream* os) { *os << s.to_string(); }

namespace {

constexpr int kFacePx = 256;

StitchOptions transparent(Interpolation i = Interpolation::kBilinear) {
  StitchOptions o;
  o.interpolation = i;
  o.background_rgba = {0, 0, 0, 0};  // alpha 0: decodes as background
  return o;
}

// 24 settings: the thesis's, the centre, one-at-a-time sweeps to +-0.5
// (SPEC §5), and eye and lens far off centre together.
const SweetSpotSettings kSettings[] = {
    {0, 0, 0, 0},
    {0.43, -0.28, 0, -0.6},
    {0.5, 0, 0, 0},
    {-0.5, 0, 0, 0},
    {0, 0.5, 0, 0},
    {0, -0.5, 0, 0},
    {0, 0, 0.5, 0},
    {0, 0, -0.5, 0},
    {0, 0, 0, 0.5},
    {0, 0, 0, -0.5},
    {0.93, -0.28, 0, -0.6},
    {0.43, 0.22, 0, -0.6},
    {0.43, -0.28, 0.5, -0.6},
    {0.43, -0.28, 0, -0.1},
    {0.8, 0.5, -0.6, -0.7},
    {-0.7, -0.6, 0.7, 0.6},
    {0.9, -0.4, 0.0, -0.9},
    {-0.3, 0.9, -0.9, 0.3},
    {0.6, 0.6, 0.6, -0.6},
    {0.0, -0.95, 0.0, 0.95},
    {0.95, 0.0, -0.95, 0.0},
    {0.2, 0.1, -0.1, -0.3},
    {-0.5, -0.5, -0.5, -0.5},
    {0.7, -0.7, 0.05, 0.05},
};

class DirectionCoded : public ::testing::TestWithParam<SweetSpotSettings> {};

TEST_P(DirectionCoded, EveryPixelDecodesToTheInverseMap) {
  const SweetSpotViewMap view(FrameGeometry{}, GetParam());
  CubeFaces faces = direction_faces(kFacePx);
  const Stitcher stitcher(WarpTable::build(view, kFacePx), transparent());
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  ASSERT_EQ(frame.type(), CV_16UC4);
  const test::DirectionCheck c = test::check_directions(frame, view, &stitcher.table());
  const double bound = direction_code_bound(kFacePx, Interpolation::kBilinear);
  // Within a texel of a cube corner: a quarter texel.
  EXPECT_LE(c.max_corner_error_rad, 0.25 * 2.0 / kFacePx + bound);
  EXPECT_LT(c.corner, 200u);
  EXPECT_GT(c.drawn, 100000u);
  EXPECT_EQ(c.wrong_background, 0u);
  RecordProperty("max_error_urad", std::to_string(c.max_error_rad * 1e6));
  RecordProperty("max_corner_error_urad", std::to_string(c.max_corner_error_rad * 1e6));
  const WarpTable& t = stitcher.table();
  const auto w = t.lookup(c.worst_x, c.worst_y);
  EXPECT_LE(c.max_error_rad, bound) << "mean " << c.mean_error_rad << " worst at " << c.worst_x << ","
                                    << c.worst_y << " face " << (w ? face_name(w->face) : "-") << " "
                                    << (w ? w->x : -1) << "," << (w ? w->y : -1);
  // A half-texel slip (the classic off-by-0.5) would cost (1/n) rad at the
  // face centre, about 17 times this bound: the test would see it.
  EXPECT_LT(bound, 0.1 / kFacePx);
}

// Cases named by their settings: "EY_0_43_EZ_m0_28_LY_0_LZ_m0_6".
std::string settings_name(const ::testing::TestParamInfo<SweetSpotSettings>& info) {
  std::string name;
  const char* labels[4] = {"EY_", "_EZ_", "_LY_", "_LZ_"};
  const double values[4] = {info.param.ey, info.param.ez, info.param.ly, info.param.lz};
  for (int k = 0; k < 4; ++k) {
    std::string v = std::to_string(values[k]);
    v.erase(v.find_last_not_of('0') + 1);
    if (v.back() == '.') v.pop_back();
    if (v[0] == '-') v[0] = 'm';
    for (char& c : v) c = c == '.' ? '_' : c;
    name += labels[k] + v;
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Settings, DirectionCoded, ::testing::ValuesIn(kSettings), settings_name);

TEST(Stitcher, NearestIsWithinHalfATexel) {
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  CubeFaces faces = direction_faces(kFacePx);
  const Stitcher stitcher(WarpTable::build(view, kFacePx), transparent(Interpolation::kNearest));
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  const test::DirectionCheck c = test::check_directions(frame, view, &stitcher.table());
  EXPECT_EQ(c.wrong_background, 0u);
  EXPECT_LE(c.max_error_rad, direction_code_bound(kFacePx, Interpolation::kNearest));
  EXPECT_LE(c.max_corner_error_rad, direction_code_bound(kFacePx, Interpolation::kNearest) + 0.5 / kFacePx);
  // and is really nearest: errors reach a good part of half a texel.
  EXPECT_GT(c.max_error_rad, 0.3 / kFacePx);
}

TEST(Stitcher, MissingFacesAndOutsideAreBackground) {
  // The thesis's four cameras: front, left, right, top (section 5.1).
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  CubeFaces faces = direction_faces(kFacePx, {Face::kFront, Face::kLeft, Face::kRight, Face::kTop});
  const WarpTable table = WarpTable::build(view, kFacePx);
  const Stitcher stitcher(table, transparent());
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  size_t on_missing = 0, on_present = 0, outside = 0;
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const auto got = decode_direction(frame.at<cv::Vec<uint16_t, 4>>(y, x));
      const auto where = table.lookup(x, y);
      if (!where) {
        ++outside;
        EXPECT_FALSE(got) << x << "," << y;
        continue;
      }
      // More than one texel inside its face: the face alone decides.
      const bool interior = where->x > 1 && where->y > 1 && where->x < kFacePx - 1 && where->y < kFacePx - 1;
      if (!interior) continue;
      if (faces.has(where->face)) {
        ++on_present;
        ASSERT_TRUE(got);
      } else {
        ++on_missing;
        EXPECT_FALSE(got) << x << "," << y << " on " << face_name(where->face);
      }
    }
  }
  EXPECT_GT(on_missing, 1000u);  // the bottom face shows at the bottom of the frame
  EXPECT_GT(on_present, 100000u);
  EXPECT_GT(outside, 100000u);
}

// Largest step between horizontally adjacent output pixels whose samples
// straddle a face edge, and the largest step between the pairs just beside
// them in the same face (the steps a smooth picture takes anyway).
struct Seam {
  double across = 0, beside = 0;
  size_t pairs = 0;
};

Seam seam_steps(const cv::Mat& frame, const WarpTable& t) {
  Seam s;
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 1; x + 2 < frame.cols; ++x) {
      const auto a = t.lookup(x, y), b = t.lookup(x + 1, y), l = t.lookup(x - 1, y), r = t.lookup(x + 2, y);
      if (!a || !b || !l || !r || a->face == b->face || l->face != a->face || r->face != b->face) continue;
      auto step = [&](int x0) {
        const cv::Vec3b p = frame.at<cv::Vec3b>(y, x0), q = frame.at<cv::Vec3b>(y, x0 + 1);
        double m = 0;
        for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(double(p[k]) - q[k]));
        return m;
      };
      s.across = std::max(s.across, step(x));
      s.beside = std::max({s.beside, step(x - 1), step(x + 1)});
      ++s.pairs;
    }
  }
  return s;
}

TEST(Stitcher, NoSeamAtFaceEdges) {
  // Eye and lens off centre put face edges at odd angles through the frame.
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const WarpTable table = WarpTable::build(view, 64);  // big texels: a seam would be plain
  const Stitcher stitcher(table);
  CubeFaces faces = smooth_faces(64);
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  const Seam s = seam_steps(frame, table);
  EXPECT_GT(s.pairs, 500u);
  EXPECT_LE(s.across, s.beside + 1.0) << "across " << s.across << " beside " << s.beside;

  // The check can fail: without the ring refresh (rings left black) every
  // edge shows.
  CubeFaces raw(64, CV_8UC3);
  for (Face f : kAllFaces) raw.set(f, smooth_face(f, 64));
  cv::Mat seamy;
  stitcher.remap_only(raw, seamy);
  EXPECT_GT(seam_steps(seamy, table).across, s.beside + 20.0);
}

TEST(Stitcher, SwappedFaceFilesAreCaught) {
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const Stitcher stitcher(WarpTable::build(view, 64), transparent());
  const auto dir = std::filesystem::temp_directory_path() / "dome_stitcher_swap_test";
  std::filesystem::create_directories(dir);
  save_cube_faces(direction_faces(64), dir.string());
  cv::Mat frame;
  CubeFaces good = load_cube_faces(dir.string());
  stitcher.stitch(good, frame);
  EXPECT_LE(test::check_directions(frame, view, &stitcher.table()).max_error_rad,
            direction_code_bound(64, Interpolation::kBilinear));
  // Swap left and right on disk: the check sees directions off by ~180 deg.
  std::filesystem::rename(dir / "left.png", dir / "tmp.png");
  std::filesystem::rename(dir / "right.png", dir / "left.png");
  std::filesystem::rename(dir / "tmp.png", dir / "right.png");
  CubeFaces swapped = load_cube_faces(dir.string());
  stitcher.stitch(swapped, frame);
  EXPECT_GT(test::check_directions(frame, view).max_error_rad, 1.0);
  // A face turned upside down is caught too.
  CubeFaces turned = direction_faces(64);
  cv::Mat top = turned.face(Face::kTop).clone();
  cv::flip(top, top, -1);
  turned.set(Face::kTop, top);
  stitcher.stitch(turned, frame);
  EXPECT_GT(test::check_directions(frame, view).max_error_rad, 0.5);
  std::filesystem::remove_all(dir);
}

TEST(Stitcher, BackgroundColourAndEightBit) {
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{});
  StitchOptions o;
  o.background_rgba = {10, 20, 30, 255};
  o.threads = 1;
  const Stitcher stitcher(WarpTable::build(view, 32), o);
  CubeFaces faces(32, CV_8UC3);
  faces.set(Face::kFront, cv::Mat(32, 32, CV_8UC3, cv::Scalar(200, 100, 50)));
  cv::Mat frame;
  stitcher.stitch(faces, frame);
  ASSERT_EQ(frame.type(), CV_8UC3);
  EXPECT_EQ(frame.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));        // BGR of the background
  EXPECT_EQ(frame.at<cv::Vec3b>(512, 512), cv::Vec3b(200, 100, 50));  // straight ahead: front
  EXPECT_EQ(frame.at<cv::Vec3b>(512, 10), cv::Vec3b(30, 20, 10));     // 88 deg left: missing left face
  CubeFaces wrong(16, CV_8UC3);
  EXPECT_THROW(stitcher.stitch(wrong, frame), InputError);
}

TEST(Stitcher, ParsesOptions) {
  EXPECT_EQ(interpolation_from_name("nearest"), Interpolation::kNearest);
  EXPECT_THROW(interpolation_from_name("cubic"), InputError);
  EXPECT_EQ(background_from_text("1,2,3")[3], 255.0);
  EXPECT_EQ(background_from_text("1,2,3,4")[3], 4.0);
  EXPECT_THROW(background_from_text("1,2"), InputError);
  EXPECT_THROW(background_from_text("1,2,300"), InputError);
  EXPECT_THROW(background_from_text("1,2,3,"), InputError);
}

}  // namespace
}  // namespace dome
