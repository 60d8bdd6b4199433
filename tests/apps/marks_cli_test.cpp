// Bad input of `dome marks` (SPEC §11, issue 4): exit 2, one line on stderr,
// no output written.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

void write_png(const std::string& path, int w, int h) {
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(h, w, CV_8U, cv::Scalar(0))));
}

void expect_bad(const std::vector<std::string>& args, const std::string& needle, const TempDir& out_dir) {
  const RunResult r = run_dome(args);
  expect_bad_input(r, needle);
  EXPECT_EQ(out_dir.count(), 0u);
}

// Fields of one CSV line (the experiment's files quote nothing).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// frames.csv names each frame's parent by its settings, which hold commas:
// every row must still have the header's fields, and each parent must be a
// frame of the same file (what plot_marks.py and a lab's scripts rely on).
TEST(MarksCli, ExperimentWritesRectangularCsvFiles) {
  TempDir out;
  const std::string dir = out.file("x");
  const RunResult r = run_dome(
      {"marks", "experiment", "--out", dir, "--steps", "1", "--no-frames", "--face-px", "256", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  int richest = 0;  // most marks in a frame of the reference set, from frames.csv
  for (const std::string name : {"frames.csv", "positions.csv"}) {
    std::ifstream in(dir + "/" + name);
    std::string line;
    ASSERT_TRUE(std::getline(in, line)) << name;
    const size_t fields = csv_fields(line).size();
    std::vector<std::string> frame_names, parents;
    int rows = 0;
    while (std::getline(in, line)) {
      const std::vector<std::string> f = csv_fields(line);
      ASSERT_EQ(f.size(), fields) << name << ": " << line;
      if (name == std::string("frames.csv")) {
        frame_names.push_back(f.front());
        if (!f.back().empty()) parents.push_back(f.back());
        // The reference set: frames with at most one setting off zero.
        if (std::count(f.begin() + 1, f.begin() + 5, "0") >= 3) richest = std::max(richest, std::stoi(f[5]));
      }
      ++rows;
    }
    EXPECT_GT(rows, 5) << name;
    for (const std::string& p : parents) {
      EXPECT_NE(std::find(frame_names.begin(), frame_names.end(), p), frame_names.end()) << p;
    }
    if (name == std::string("frames.csv")) {
      EXPECT_EQ(parents.size() + 1, frame_names.size());  // only the start frame has no parent
      EXPECT_EQ(summary.at("start_frame_marks").get<int>(), richest);
    }
  }
}

TEST(MarksCli, ExtractRejectsNonImageAndEmptyFile) {
  TempDir dir, out;
  const std::string text = dir.write("f.png", "this is not a png\n");
  const std::string empty = dir.write("e.png", "");
  expect_bad({"marks", "extract", "--in", text, "--out", out.file("m.csv")}, "not an image", out);
  expect_bad({"marks", "extract", "--in", empty, "--out", out.file("m.csv")}, "empty", out);
}

TEST(MarksCli, ExperimentRejectsAMarkLayoutThatDoesNotFit) {
  TempDir out;
  expect_bad({"marks", "experiment", "--out", out.file("x"), "--first-mark", "20"},
             "--first-mark: the first mark must fit", out);
  expect_bad({"marks", "experiment", "--out", out.file("x"), "--mark-spacing", "-1"},
             "--mark-spacing: must be a positive number", out);
}

TEST(MarksCli, ValidateRejectsMismatchedFrames) {
  TempDir frames, out;
  write_png(frames.file("frame_0_0_0_0.png"), 1024, 768);
  write_png(frames.file("frame_0.1_0_0_0.png"), 640, 480);
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--out", out.file("v")}, "640 x 480",
             out);  // named as differing in size, or from the frame geometry
}

TEST(MarksCli, ValidateRejectsMissingReferenceFrame) {
  TempDir frames, out;
  write_png(frames.file("frame_0.1_0_0_0.png"), 1024, 768);
  write_png(frames.file("frame_0.2_0_0_0.png"), 1024, 768);
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--out", out.file("v")},
             "reference frame", out);
}

TEST(MarksCli, ValidateRejectsSettingsTableNotMatchingFrames) {
  TempDir frames, table, out;
  write_png(frames.file("a.png"), 1024, 768);
  write_png(frames.file("b.png"), 1024, 768);
  const std::string csv = table.write("s.csv", "file,EY,EZ,LY,LZ\na.png,0,0,0,0\nc.png,0.1,0,0,0\n");
  expect_bad(
      {"marks", "validate", "--frames", frames.path().string(), "--settings", csv, "--out", out.file("v")},
      "c.png", out);
  const std::string short_csv = table.write("t.csv", "file,EY,EZ,LY,LZ\na.png,0,0,0,0\n");
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--settings", short_csv, "--out",
              out.file("v")},
             "b.png", out);
}

}  // namespace
}  // namespace dome::test
