// Exact display mode of the front end (SPEC §7b, issue 9): `DriveSession`
// with DisplayMode::kExact and `dome drive --display exact`.
//
// An independent check: SPIClops mode is, by SPEC §3, the exact geometry of
// the ideal lens unturned at L = (0, LY, LZ) with the eye at E = (0, EY, EZ)
// (dome radii), except that it does not cut the frame at the screen's rim.
// So an exact-mode drive with that lens, pose and eye shows the SPIClops
// frame wherever the dome point is on the screen, and black exactly where it
// is not; a turned lens changes the frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/drive/drive_session.h"
#include "projection/core/error.h"
#include "projection/exact_view_map.h"
#include "projection/sweet_spot.h"
#include "tests/apps/cli_test_util.h"
#include "tests/apps/image_hash_util.h"

namespace dome::drive {
namespace {

// LZ = -0.45: the lens sits behind the rim plane (z = -0.55 m), so the
// frame's periphery lights points off the screen.
const SweetSpotSettings kSettings{0.43, -0.28, 0.0, -0.45};

DriveOptions base() {
  DriveOptions o;
  o.world = "track";
  o.face_px = 128;
  o.frame = FrameGeometry::circle_spanning_width(512, 384);
  o.hud = false;
  o.threads = 1;
  o.settings = kSettings;
  return o;
}

ExactDisplay ideal_exact(const FrameGeometry& frame, double pitch_rad = 0.0) {
  ExactDisplay x;
  x.lens = std::make_shared<IdealLensModel>(frame);
  x.pose.position_m = {0, kSettings.ly, kSettings.lz};  // radius 1 m: radii are metres
  x.pose.pitch_rad = pitch_rad;
  x.eye_m = {0, kSettings.ey, kSettings.ez};
  return x;
}

cv::Mat drive_frame(const DriveOptions& o) {
  DriveSession s(o);
  s.command(sim::control::Command::kForward);
  s.command(sim::control::Command::kLeft);
  for (int i = 0; i < 20; ++i) s.advance(1.0 / 60);
  return s.render().clone();
}

TEST(DriveExact, ShowsTheSpiclopsFrameOnTheScreenAndBlackOffIt) {
  DriveOptions spiclops = base();
  DriveOptions exact = base();
  exact.display = DisplayMode::kExact;
  exact.exact = ideal_exact(exact.frame);
  const cv::Mat a = drive_frame(spiclops), b = drive_frame(exact);
  const SweetSpotViewMap sv(spiclops.frame, kSettings);
  const ExactViewMap ev(exact.exact->lens, exact.exact->pose, exact.exact->eye_m, exact.exact->dome);
  int on = 0, on_differ = 0, off = 0, off_black = 0, off_spiclops_lit = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      if (!sv.view_from_pixel(p)) continue;
      const cv::Vec3b pa = a.at<cv::Vec3b>(y, x), pb = b.at<cv::Vec3b>(y, x);
      if (ev.view_from_pixel(p)) {
        ++on;
        on_differ += pa != pb;
      } else {
        ++off;
        off_black += pb == cv::Vec3b(0, 0, 0);
        off_spiclops_lit += pa != cv::Vec3b(0, 0, 0);
      }
    }
  ASSERT_GT(on, 100000);
  // Two formulas for one geometry: the texel coordinates agree to rounding,
  // so at most a few pixels (1/32-texel fixed point) differ.
  EXPECT_LE(on_differ, on / 1000) << on_differ << " of " << on;
  // The ring off the screen: a few per cent of the circle, black in exact
  // mode, the scene in SPIClops mode.
  EXPECT_GT(off, on / 50);
  EXPECT_EQ(off_black, off);
  EXPECT_GT(off_spiclops_lit, off * 9 / 10);
  RecordProperty("on_screen", on);
  RecordProperty("off_screen", off);
}

TEST(DriveExact, FramesAreDeterministicAndATurnedLensChangesThem) {
  DriveOptions exact = base();
  exact.display = DisplayMode::kExact;
  exact.exact = ideal_exact(exact.frame);
  const cv::Mat a = drive_frame(exact), b = drive_frame(exact);
  EXPECT_EQ(test::image_hash(a), test::image_hash(b));
  DriveOptions pitched = exact;
  pitched.exact = ideal_exact(exact.frame, 5.0 * M_PI / 180);
  const cv::Mat c = drive_frame(pitched);
  cv::Mat diff;
  cv::absdiff(a, c, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  // A 5-degree pitch moves the view by about 14 px at this size: most of the
  // textured frame changes.
  EXPECT_GT(cv::countNonZero(diff), a.rows * a.cols / 4);
}

TEST(DriveExact, ExactModeWithoutALensOrForAnotherFrameIsBadInput) {
  DriveOptions o = base();
  o.display = DisplayMode::kExact;
  EXPECT_THROW(DriveSession{o}, InputError);
  FrameGeometry other = o.frame;
  other.width = 640;
  o.exact = ideal_exact(other);
  EXPECT_THROW(DriveSession{o}, InputError);
  DriveSession s(base());  // SPIClops; switching to exact without a lens is refused, nothing changes
  EXPECT_THROW(s.set_display(DisplayMode::kExact), InputError);
  EXPECT_EQ(s.options().display, DisplayMode::kDome);
}

// A `dome subject` profile for subject s01 (thesis settings) with this "lens".
std::string subject_profile(const std::string& lens) {
  return R"({"format": "dome-subject", "version": 1, "name": "s01", "eye_level_m": 1.2, "eye_distance_m": 0.3,
    "lens": )" +
         lens + R"(,
    "settings": {"EY": 0.43, "EZ": -0.28, "LY": 0.0, "LZ": -0.6},
    "settings_full": {"EY": 0.43, "EZ": -0.28, "LY": 0.0, "LZ": -0.6},
    "mean_error_rad": 0, "lost": 0, "geometric_error_rad": 0, "exact_error_rad": 0})";
}

TEST(DriveExactCli, SubjectProfileWithMountReadingsDrivesInExactMode) {
  test::TempDir dir;
  const std::string profile =
      dir.write("s01.json", subject_profile(R"({"mount": {"bar_m": 0.85, "rail_m": 0.35, "pitch_deg": 0}})"));
  const test::RunResult r =
      test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("f"), "--face-px", "64",
                      "--display", "exact", "--profile", profile, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["display"], "exact");
  ASSERT_TRUE(j["eye_m"].is_array());
  EXPECT_LT(j["eye_m"][2].get<double>(), 1.0);
}

TEST(DriveExactCli, ExactWithoutALensSaysSoInOneLineAndWritesNothing) {
  test::TempDir dir;
  const test::RunResult r =
      test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("f"), "--display", "exact"});
  test::expect_bad_input(r, "exact mode needs the lens");
  EXPECT_FALSE(std::filesystem::exists(dir.file("f")));
}

// With the lens `dome lens fit` makes from the bundled survey: exact mode
// from --lens and from a `dome subject` profile naming that lens file beside
// it; a display of another frame size exits 2 in one line and writes nothing.
TEST(DriveExactCli, CalibratedLensFromAFileOrAProfileAndAnotherFrameSize) {
  test::TempDir dir;
  const std::string lens = dir.file("L.json");
  const test::RunResult fit =
      test::run_dome({"lens", "fit", "--survey",
                      std::string(DOME_SOURCE_DIR) + "/testdata/survey/survey.json", "--out", lens});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const test::RunResult a = test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("a"),
                                            "--face-px", "64", "--display", "exact", "--lens", lens,
                                            "--setup", "low", "--eye-height", "1.2", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["display"], "exact");
  const std::string profile = dir.write("s01.json", subject_profile(R"({"file": "L.json", "setup": "low"})"));
  const test::RunResult b =
      test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("b"), "--face-px", "64",
                      "--display", "exact", "--profile", profile, "--json"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const test::RunResult c =
      test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("c"), "--display", "exact",
                      "--profile", profile, "--width", "800", "--height", "600"});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(test::line_count(c.err), 1) << c.err;
  EXPECT_NE(c.err.find("800 x 600"), std::string::npos) << c.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c")));
  // The SPIClops display needs only the profile's settings: it says in one
  // line that exact mode is unavailable and carries on.
  const test::RunResult d = test::run_dome(
      {"drive",       "--headless", "--frames",        "2",   "--out",    dir.file("d"), "--face-px",   "64",
       "--profile",   profile,      "--width",         "800", "--height", "600",         "--circle-cx", "400",
       "--circle-cy", "400",        "--circle-radius", "400"});
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(test::line_count(d.err), 1) << d.err;
  EXPECT_NE(d.err.find("exact mode unavailable"), std::string::npos) << d.err;
}

TEST(DriveExactCli, TheProfileDomeSubjectWritesIsTheOneTheFrontEndLoads) {
  test::TempDir dir;
  const std::string lens = dir.file("L.json");
  ASSERT_EQ(test::run_dome({"lens", "fit", "--survey",
                            std::string(DOME_SOURCE_DIR) + "/testdata/survey/survey.json", "--out", lens})
                .exit_code,
            0);
  const std::string profile = dir.file("s01.json");
  const test::RunResult subject = test::run_dome(
      {"subject", "--lens", lens, "--setup", "low", "--eye-height", "1.2", "--out", profile, "--json"});
  ASSERT_EQ(subject.exit_code, 0) << subject.err;
  const nlohmann::json settings = nlohmann::json::parse(subject.out);
  const test::RunResult drive =
      test::run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("f"), "--face-px", "64",
                      "--display", "exact", "--profile", profile, "--json"});
  ASSERT_EQ(drive.exit_code, 0) << drive.err;
  const nlohmann::json d = nlohmann::json::parse(drive.out);
  // The drive uses the subject's settings and the subject's eye, bit for bit.
  EXPECT_EQ(d["settings"], (nlohmann::json{settings["EY"], settings["EZ"], settings["LY"], settings["LZ"]}));
  EXPECT_EQ(d["eye_m"], settings["eye_m"]);
  // The profile names its frame: another display size is refused in one line.
  const test::RunResult other = test::run_dome({"drive", "--headless", "--frames", "2", "--out",
                                                dir.file("g"), "--profile", profile, "--width", "800"});
  test::expect_bad_input(other, "s01.json:frame: the profile is for 1024 x 768 frames");
}

}  // namespace
}  // namespace dome::drive
