// Bad input of `dome marks` (SPEC §11, issue 4): exit 2, one line on stderr,
// no output written.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

void write_png(const std::string& path, int w, int h) {
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(h, w, CV_8U, cv::Scalar(0))));
}

void expect_bad(const std::vector<std::string>& args, const std::string& needle, const TempDir& out_dir) {
  const RunResult r = run_dome(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(out_dir.count(), 0u);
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
  expect_bad({"marks", "experiment", "--out", out.file("x"), "--first-mark", "20"}, "first_mark_m", out);
  expect_bad({"marks", "experiment", "--out", out.file("x"), "--mark-spacing", "-1"}, "mark_spacing_m", out);
}

TEST(MarksCli, ValidateRejectsMismatchedFrames) {
  TempDir frames, out;
  write_png(frames.file("frame_0_0_0_0.png"), 1024, 768);
  write_png(frames.file("frame_0.1_0_0_0.png"), 640, 480);
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--out", out.file("v")}, "640 x 480", out);  // named as differing in size, or from the frame geometry
}

TEST(MarksCli, ValidateRejectsMissingReferenceFrame) {
  TempDir frames, out;
  write_png(frames.file("frame_0.1_0_0_0.png"), 1024, 768);
  write_png(frames.file("frame_0.2_0_0_0.png"), 1024, 768);
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--out", out.file("v")}, "reference frame",
             out);
}

TEST(MarksCli, ValidateRejectsSettingsTableNotMatchingFrames) {
  TempDir frames, table, out;
  write_png(frames.file("a.png"), 1024, 768);
  write_png(frames.file("b.png"), 1024, 768);
  const std::string csv = table.write("s.csv", "file,EY,EZ,LY,LZ\na.png,0,0,0,0\nc.png,0.1,0,0,0\n");
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--settings", csv, "--out", out.file("v")},
             "c.png", out);
  const std::string short_csv = table.write("t.csv", "file,EY,EZ,LY,LZ\na.png,0,0,0,0\n");
  expect_bad({"marks", "validate", "--frames", frames.path().string(), "--settings", short_csv, "--out",
              out.file("v")},
             "b.png", out);
}

}  // namespace
}  // namespace dome::test
