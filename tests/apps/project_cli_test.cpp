// End-to-end tests of `dome project` (SPEC §11).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "projection/core/csv.h"
#include "projection/sweet_spot.h"
#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

const char* kSettings = "--settings=0.43,-0.28,0,-0.6";

TEST(ProjectCli, MapsPointsAndMatchesTheLibrary) {
  TempDir dir;
  const std::string in = dir.write("in.csv", "x_px,y_px\n512,512\n600,300\n10,10\n300.25,700.5\n");
  const auto summary =
      json_of(run_dome({"project", kSettings, "--in", in, "--out", dir.file("out.csv"), "--json"}));
  EXPECT_EQ(summary["points"], 4);
  const CsvFile out = CsvFile::read(dir.file("out.csv"));
  out.require_header({"x_px", "y_px", "visible"});
  ASSERT_EQ(out.records().size(), 4u);
  const SweetSpotMap map(FrameGeometry{}, SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const Eigen::Vector2d inputs[] = {{512, 512}, {600, 300}, {10, 10}, {300.25, 700.5}};
  int visible = 0;
  for (size_t i = 0; i < 4; ++i) {
    const MappedPixel m = map.frame_from_reference(inputs[i]);
    const auto& rec = out.records()[i];
    // Shortest round-trip output: the same double, bit for bit.
    EXPECT_EQ(out.number(rec, 0), m.pixel.x());
    EXPECT_EQ(out.number(rec, 1), m.pixel.y());
    EXPECT_EQ(out.number(rec, 2), m.visible ? 1.0 : 0.0);
    visible += m.visible;
  }
  EXPECT_EQ(summary["visible"], visible);
}

TEST(ProjectCli, InverseUndoesForward) {
  TempDir dir;
  const std::string in = dir.write("in.csv", "x_px,y_px\n512,512\n640,400\n420,600\n");
  ASSERT_EQ(run_dome({"project", kSettings, "--in", in, "--out", dir.file("fwd.csv")}).exit_code, 0);
  // fwd.csv has an extra column; strip it for the inverse.
  const CsvFile fwd = CsvFile::read(dir.file("fwd.csv"));
  std::string text = "x_px,y_px\n";
  for (const auto& r : fwd.records()) text += fwd.text(r, 0) + "," + fwd.text(r, 1) + "\n";
  const std::string mid = dir.write("mid.csv", text);
  const RunResult r =
      run_dome({"project", kSettings, "--inverse", "--in", mid, "--out", dir.file("back.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvFile back = CsvFile::read(dir.file("back.csv"));
  const double expect[3][2] = {{512, 512}, {640, 400}, {420, 600}};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(back.number(back.records()[i], 0), expect[i][0], 1e-9);
    EXPECT_NEAR(back.number(back.records()[i], 1), expect[i][1], 1e-9);
  }
}

// Bad input: exit 2, one line on stderr naming file, line and field, and no
// output file.
// `csv` nullptr: no input file at all.
BadInput project_case(const char* name, const char* csv, const char* settings, const char* expect) {
  BadInput c{
      name,
      {"project", std::string("--settings=") + settings, "--in", "{dir}/in.csv", "--out", "{dir}/out.csv"},
      {},
      expect};
  if (csv) {
    c.files.emplace_back("in.csv", csv);
  } else {
    c.args[3] = "{dir}/missing.csv";
  }
  return c;
}

class ProjectBadInput : public BadInputTest {};
TEST_P(ProjectBadInput, ExitsTwoWithOneLineAndNoOutput) { expect_bad_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, ProjectBadInput,
    ::testing::Values(
        project_case("missing_column", "x_px\n1\n", "0,0,0,0", "in.csv:1: y_px: missing column"),
        project_case("extra_column", "x_px,y_px,z\n1,2,3\n", "0,0,0,0", "in.csv:1: z: unexpected column"),
        project_case("short_row", "x_px,y_px\n1,2\n3\n", "0,0,0,0", "in.csv:3: expected 2 fields"),
        project_case("text", "x_px,y_px\n1,2\n3,abc\n", "0,0,0,0",
                     "in.csv:3: y_px: expected a finite number, got 'abc'"),
        project_case("nan", "x_px,y_px\nnan,2\n", "0,0,0,0", "in.csv:2: x_px"),
        project_case("infinity", "x_px,y_px\n1,-inf\n", "0,0,0,0", "in.csv:2: y_px"),
        project_case("empty_file", "", "0,0,0,0", "in.csv: the file is empty"),
        project_case("unreadable", nullptr, "0,0,0,0", "missing.csv: no such file"),
        project_case("eye_outside", "x_px,y_px\n1,2\n", "0.8,0.6,0,0", "--settings: the eye"),
        project_case("lens_outside", "x_px,y_px\n1,2\n", "0,0,0.6,-0.8", "--settings: the lens"),
        project_case("three_settings", "x_px,y_px\n1,2\n", "0,0,0",
                     "--settings: expected four finite numbers EY,EZ,LY,LZ"),
        project_case("nan_setting", "x_px,y_px\n1,2\n", "0,nan,0,0",
                     "--settings: expected four finite numbers")),
    ParamName{});

TEST(ProjectCli, UnknownOptionAndHelp) {
  const RunResult bad = run_dome({"project", "--bogus"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(line_count(bad.err), 1) << bad.err;
  const RunResult help = run_dome({"project", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--inverse"), std::string::npos);
}

TEST(ProjectCli, OutputFolderMissingIsBadInput) {
  TempDir dir;
  const std::string in = dir.write("in.csv", "x_px,y_px\n1,2\n");
  const RunResult r = run_dome({"project", kSettings, "--in", in, "--out", dir.file("no/such/out.csv")});
  expect_bad_input(r);
}

}  // namespace
}  // namespace dome::test
