// End-to-end tests of `dome faces`, `dome stitch` and `dome bench stitch`
// (SPEC §11): a stitched frame checked against the library, the warp-mesh
// export, and every bad input of issue 3 (exit 2, one line, nothing written).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "projection/angles.h"
#include "projection/direction_code.h"
#include "projection/stitcher.h"
#include "projection/view_map.h"
#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

const char* kSettings = "--settings=0.43,-0.28,0,-0.6";

std::string make_faces(const TempDir& dir, const std::string& kind, int n,
                       const std::string& name = "faces") {
  const std::string out = dir.file(name);
  const RunResult r = run_dome({"faces", "--kind", kind, "--face-px", std::to_string(n), "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(StitchCli, DirectionCodedFrameMatchesTheInverseMap) {
  TempDir dir;
  const std::string faces = make_faces(dir, "direction", 128);
  const auto j = json_of(run_dome(
      {"stitch", "--faces", faces, "--out", dir.file("f.png"), kSettings, "--background=0,0,0,0", "--json"}));
  EXPECT_EQ(j["face_px"], 128);
  EXPECT_EQ(j["bits"], 16);
  const cv::Mat frame = cv::imread(dir.file("f.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(frame.type(), CV_16UC4);
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  double worst = 0;
  size_t checked = 0;
  for (int y = 0; y < 768; y += 7) {
    for (int x = 0; x < 1024; x += 7) {
      const auto want = view.view_from_pixel({x + 0.5, y + 0.5});
      const auto got = decode_direction(frame.at<cv::Vec<uint16_t, 4>>(y, x));
      ASSERT_EQ(want.has_value(), got.has_value()) << x << "," << y;
      if (!want) continue;
      worst = std::max(worst, angle_between(*want, *got));
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000u);
  // A quarter texel at most (cube corners included); 1/128 rad is 0.5 texel.
  EXPECT_LT(worst, 0.5 / 128);
}

TEST(StitchCli, WarpMeshAndMapsAreWritten) {
  TempDir dir;
  const std::string faces = make_faces(dir, "smooth", 64);
  const RunResult r =
      run_dome({"stitch", "--faces", faces, "--out", dir.file("f.png"), kSettings, "--mesh-out",
                dir.file("mesh.txt"), "--mesh-step", "16", "--maps-out", dir.file("maps.npy")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream mesh(dir.file("mesh.txt"));
  int type = 0, nx = 0, ny = 0;
  mesh >> type >> nx >> ny;
  EXPECT_EQ(type, 2);
  EXPECT_EQ(nx, 1024 / 16 + 1);
  EXPECT_EQ(ny, 768 / 16 + 1);
  EXPECT_EQ(std::filesystem::file_size(dir.file("maps.npy")), 128u + 1024u * 768u * 8u);
}

TEST(BenchCli, PrintsExactlyTheSpecKeys) {
  const auto j = json_of(run_dome({"bench", "stitch", "--frames", "3", "--face-px", "64", "--width", "256",
                                   "--height", "192", "--threads", "1", "--json"}));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"face_px", "fps", "height", "ms_per_frame", "threads", "width"}));
  EXPECT_EQ(j["threads"], 1);
  EXPECT_NEAR(j["fps"].get<double>() * j["ms_per_frame"].get<double>(), 1000.0, 1e-6);
}

// Bad input: exit 2, one line on stderr naming the problem, no output file.
struct BadFaces {
  const char* name;
  // What goes into the faces folder: name -> (size, kind) or raw text.
  std::vector<std::pair<std::string, cv::Mat>> images;
  std::vector<std::pair<std::string, std::string>> texts;
  const char* settings;
  const char* expect;
};
void PrintTo(const BadFaces& c, std::ostream* os) { *os << c.name; }

cv::Mat img(int w, int h) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(90, 100, 110)); }

class StitchBadInput : public ::testing::TestWithParam<BadFaces> {};

TEST_P(StitchBadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const BadFaces& c = GetParam();
  TempDir dir;
  const std::filesystem::path faces = dir.path() / "faces";
  std::filesystem::create_directories(faces);
  for (const auto& [name, m] : c.images) ASSERT_TRUE(cv::imwrite((faces / name).string(), m));
  for (const auto& [name, text] : c.texts) std::ofstream(faces / name) << text;
  const std::string out = dir.file("f.png");
  const size_t before = dir.count();
  const RunResult r = run_dome({"stitch", "--faces", faces.string(), "--out", out,
                                std::string("--settings=") + c.settings, "--mesh-out", dir.file("m.txt")});
  expect_bad_input(r, c.expect);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(dir.count(), before) << "something was written";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, StitchBadInput,
    ::testing::Values(
        BadFaces{"not_square", {{"front.png", img(64, 32)}}, {}, "0,0,0,0", "front.png: face is 64 x 32"},
        BadFaces{"mixed_sizes",
                 {{"front.png", img(64, 64)}, {"left.png", img(32, 32)}},
                 {},
                 "0,0,0,0",
                 "all faces must have the same size"},
        BadFaces{"not_an_image",
                 {{"front.png", img(64, 64)}},
                 {{"top.png", "hello"}},
                 "0,0,0,0",
                 "top.png:image: not an image that OpenCV can read"},
        BadFaces{"unknown_name",
                 {{"front.png", img(64, 64)}, {"sky.png", img(64, 64)}},
                 {},
                 "0,0,0,0",
                 "sky.png: unknown face name 'sky'"},
        BadFaces{"no_faces", {}, {{"notes.txt", "no faces here"}}, "0,0,0,0", "no face images"},
        BadFaces{"eye_outside", {{"front.png", img(64, 64)}}, {}, "0.8,0.7,0,0", "--settings: the eye"},
        BadFaces{"lens_outside", {{"front.png", img(64, 64)}}, {}, "0,0,0.99,-0.2", "--settings: the lens"},
        BadFaces{"three_settings",
                 {{"front.png", img(64, 64)}},
                 {},
                 "0,0,0",
                 "--settings: expected four finite numbers EY,EZ,LY,LZ"}),
    ParamName{});

TEST(StitchCli, UnreadableFileAndMissingFolder) {
  TempDir dir;
  const std::string faces = make_faces(dir, "smooth", 32);
  std::filesystem::permissions(std::filesystem::path(faces) / "top.png", std::filesystem::perms::none);
  const bool root = ::geteuid() == 0;  // root reads anything
  RunResult r = run_dome({"stitch", "--faces", faces, "--out", dir.file("f.png"), kSettings});
  if (!root) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("top.png: cannot read the file as an image"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("f.png")));
  }
  r = run_dome({"stitch", "--faces", dir.file("nowhere"), "--out", dir.file("g.png"), kSettings});
  expect_bad_input(r, "nowhere: not a folder");
  r = run_dome({"stitch", "--faces", faces, "--out", dir.file("g.png"), kSettings, "--interp", "cubic"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--interp"), std::string::npos) << r.err;
  r = run_dome({"stitch", "--faces", faces, "--out", dir.file("g.png")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--settings"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("g.png")));
}

TEST(FacesCli, BadInput) {
  TempDir dir;
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"faces", "--kind", "plaid", "--out", dir.file("a")},
                                             {"faces", "--only", "front,sky", "--out", dir.file("b")},
                                             {"faces", "--face-px", "0", "--out", dir.file("c")}}) {
    const RunResult r = run_dome(args);
    expect_bad_input(r);
  }
  EXPECT_EQ(dir.count(), 0u);
}

}  // namespace
}  // namespace dome::test
