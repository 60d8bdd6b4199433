#include "projection/core/csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "projection/core/error.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

std::string error_of(const std::string& text) {
  return test::error_of([&] {
    const CsvFile csv = CsvFile::parse(text, "in.csv");
    csv.require_header({"x_px", "y_px"});
    for (const auto& r : csv.records()) {
      csv.number(r, 0);
      csv.number(r, 1);
    }
  });
}

TEST(Csv, ReadsNumbersAndSkipsBlankAndCommentLines) {
  const CsvFile csv = CsvFile::parse("x_px,y_px\r\n1,2.5\n\n# note\n -3e2 , +4\n", "in.csv");
  ASSERT_EQ(csv.records().size(), 2u);
  EXPECT_EQ(csv.number(csv.records()[0], 1), 2.5);
  EXPECT_EQ(csv.number(csv.records()[1], 0), -300.0);
  EXPECT_EQ(csv.number(csv.records()[1], 1), 4.0);
  EXPECT_EQ(csv.records()[1].line, 5);
}

TEST(Csv, ErrorsNameFileLineAndField) {
  EXPECT_EQ(error_of(""), "in.csv: the file is empty (expected a header line)");
  EXPECT_EQ(error_of("x_px\n1\n"), "in.csv:1: y_px: missing column (expected header: x_px,y_px)");
  EXPECT_EQ(error_of("x_px,y_px,z\n1,2,3\n"), "in.csv:1: z: unexpected column (expected header: x_px,y_px)");
  EXPECT_EQ(error_of("y_px,x_px\n1,2\n"), "in.csv:1: columns out of order (expected x_px,y_px)");
  EXPECT_EQ(error_of("x_px,y_px\n1,2\n3\n"), "in.csv:3: expected 2 fields (x_px,y_px), got 1");
  EXPECT_EQ(error_of("x_px,y_px\n1,2\n3,abc\n"), "in.csv:3: y_px: expected a finite number, got 'abc'");
  EXPECT_EQ(error_of("x_px,y_px\nnan,2\n"), "in.csv:2: x_px: expected a finite number, got 'nan'");
  EXPECT_EQ(error_of("x_px,y_px\n1,inf\n"), "in.csv:2: y_px: expected a finite number, got 'inf'");
  EXPECT_EQ(error_of("x_px,y_px\n1,\n"), "in.csv:2: y_px: empty field, expected a number");
  EXPECT_EQ(error_of("x_px,y_px\n1,2x\n"), "in.csv:2: y_px: expected a finite number, got '2x'");
  EXPECT_EQ(error_of("x_px,y_px\n1,1e999\n"), "in.csv:2: y_px: expected a finite number, got '1e999'");
  // Found by reading the parser while fuzzing: column() took the first of two.
  EXPECT_EQ(error_of("x_px,x_px\n1,2\n"), "in.csv:1: x_px: the column appears twice in the header");
}

TEST(Csv, UnreadableFile) {
  try {
    CsvFile::read("/nonexistent/in.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/in.csv: no such file (check the path)");
  }
}

TEST(Csv, CutLastLineIsDroppedOnlyWhenAsked) {
  const std::string text = "t,x\n0,1\n1,2\n2";  // a writer killed mid-line
  EXPECT_THROW(CsvFile::parse(text, "log.csv"), InputError);
  const CsvFile csv = CsvFile::parse(text, "log.csv", /*drop_cut_last_line=*/true);
  ASSERT_EQ(csv.records().size(), 2u);
  EXPECT_TRUE(csv.records()[1].terminated);
  const CsvFile whole = CsvFile::parse("t,x\n0,1\n1,2", "log.csv", true);
  ASSERT_EQ(whole.records().size(), 2u);
  EXPECT_FALSE(whole.records()[1].terminated);  // complete but unterminated: kept, and marked
}

TEST(Csv, HeaderAfterCommentsIsFoundAndNamedByItsLine) {
  const CsvFile csv = CsvFile::parse("# made by hand\n\nx_px,y_px\n1,2\n", "in.csv");
  EXPECT_EQ(csv.header_line(), 3);
  try {
    csv.require_header({"x_px", "z_px"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in.csv:3: z_px: missing column (expected header: x_px,z_px)");
  }
}

TEST(Csv, WrittenTablesReadBackExactly) {
  CsvWriter w("name,x,n");
  w.text("a").number(0.1).integer(-3).end_row();
  w.text("b").number(1.0 / 3.0).integer(7).end_row();
  w.empty().number(std::nan("")).integer(0).end_row();
  EXPECT_EQ(w.str(), "name,x,n\na,0.1,-3\nb,0.3333333333333333,7\n,nan,0\n");
  const CsvFile csv = CsvFile::parse(w.str(), "w.csv");
  ASSERT_EQ(csv.records().size(), 3u);
  EXPECT_EQ(csv.number(csv.records()[1], 1), 1.0 / 3.0);  // bit for bit
  EXPECT_EQ(csv.text(csv.records()[2], 0), "");
}

}  // namespace
}  // namespace dome
