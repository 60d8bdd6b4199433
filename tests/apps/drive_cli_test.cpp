// End-to-end tests of `dome drive --headless` and its bad inputs (issue 9):
// exit code 2, one line on stderr, nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "projection/core/text.h"
#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

TEST(DriveCli, HeadlessWritesFramesLogAndFrameRate) {
  TempDir dir;
  const std::string out = dir.file("frames");
  const auto j = json_of(run_dome({"drive", "--headless", "--frames", "6", "--save-every", "3", "--out", out,
                                   "--world", "hall", "--commands", "F,F", "--command-interval", "0.01",
                                   "--face-px", "128", "--log", dir.file("run.csv"), "--json"}));
  EXPECT_EQ(j["frames"], 6);
  EXPECT_GT(j["fps"].get<double>(), 0);
  ASSERT_EQ(j["written"].size(), 3u);  // frames 0, 3 and the last
  for (const auto& f : j["written"]) EXPECT_TRUE(std::filesystem::exists(f.get<std::string>()));
  // Two FORWARDs: (50, 50) -> the chair moves forward (+y from the hall's start, heading 90 deg).
  EXPECT_GT(j["final_pose"][1].get<double>(), 1.5);
  const std::string log = read_text_file(dir.file("run.csv"));
  EXPECT_EQ(log.rfind("t,x,y,heading,v,omega,left,right,state,event", 0), 0u);
  EXPECT_NE(log.find("cmd:FORWARD"), std::string::npos);
}

TEST(DriveCli, HeadlessFramesAreDeterministic) {
  TempDir dir;
  for (const char* sub : {"a", "b"}) {
    const RunResult r =
        run_dome({"drive", "--headless", "--frames", "4", "--out", dir.file(sub), "--world", "track",
                  "--commands", "F,L", "--command-interval", "0.02", "--face-px", "128"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = read_text_file(dir.file("a/frame_00003.png")),
                    b = read_text_file(dir.file("b/frame_00003.png"));
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

void expect_bad(const std::vector<std::string>& args, const TempDir& dir, size_t files_before) {
  const RunResult r = run_dome(args);
  expect_bad_input(r);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(dir.count(), files_before);
}

TEST(DriveCli, BadInputsExit2WithOneLineAndWriteNothing) {
  TempDir dir;
  expect_bad({"drive", "--headless", "--frames", "2", "--out", dir.file("o"), "--world", "nowhere"}, dir, 0);
  expect_bad({"drive", "--headless", "--frames", "2"}, dir, 0);  // no --out
  expect_bad({"drive", "--headless", "--frames", "2", "--out", dir.file("o"), "--commands", "F,X"}, dir, 0);
  expect_bad({"drive", "--headless", "--frames", "2", "--out", dir.file("o"), "--settings=1.2,0,0,0"}, dir,
             0);
  expect_bad({"drive", "--headless", "--frames", "2", "--out", dir.file("o"), "--display", "cinema"}, dir, 0);
}

TEST(DriveCli, ProfileForAnotherFrameSizeExits2) {
  TempDir dir;
  const std::string p =
      dir.write("s01.json", R"({"format": "dome-subject", "version": 2, "name": "s01", "eye_level_m": 1.1,
                      "eye_distance_m": 0.3, "settings": {"EY": 0.4, "EZ": -0.3, "LY": 0, "LZ": -0.6},
                      "frame": {"width": 800, "height": 600, "circle_centre_px": [400, 400], "circle_radius_px": 400}})");
  const RunResult r =
      run_dome({"drive", "--headless", "--frames", "2", "--out", dir.file("o"), "--profile", p});
  expect_bad_input(r, "800 x 600");
  EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
}

TEST(DriveCli, NoDisplaySaysSoInOneLineAndExits2) {
  TempDir dir;
  // The child inherits this environment: no X display, SDL told to use X11.
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  setenv("SDL_VIDEODRIVER", "x11", 1);
  const RunResult r = run_dome({"drive", "--windowed", "--frames", "2", "--world", "hall"});
  if (old) setenv("DISPLAY", saved.c_str(), 1);
  unsetenv("SDL_VIDEODRIVER");
  expect_bad_input(r, "--headless");
  EXPECT_EQ(dir.count(), 0u);
}

}  // namespace
}  // namespace dome::test
