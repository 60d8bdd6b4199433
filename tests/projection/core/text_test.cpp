// Strict numbers in, shortest numbers out, comma lists.
#include "projection/core/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "projection/core/error.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

TEST(Text, ParseFiniteDoubleAcceptsOnlyAWholeFiniteNumber) {
  double v = 0;
  EXPECT_TRUE(parse_finite_double("0.125", &v));
  EXPECT_EQ(v, 0.125);
  EXPECT_TRUE(parse_finite_double(" +4 ", &v));
  EXPECT_EQ(v, 4.0);
  EXPECT_TRUE(parse_finite_double("-3e2", &v));
  EXPECT_EQ(v, -300.0);
  EXPECT_FALSE(parse_finite_double("", &v));
  EXPECT_FALSE(parse_finite_double("1.0.0", &v));
  EXPECT_FALSE(parse_finite_double("2x", &v));
  EXPECT_FALSE(parse_finite_double("-inf", &v));
  EXPECT_FALSE(parse_finite_double("NaN", &v));
  EXPECT_FALSE(parse_finite_double("1e999", &v));
  EXPECT_FALSE(parse_finite_double("0x10", &v));
}

TEST(Text, NumbersPrintShortestAndReadBackExactly) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(-0.28), "-0.28");
  EXPECT_EQ(number_text(1e-7), "1e-07");
  for (const double x :
       {1.0 / 3.0, 2.0 / 7.0, 6.02214076e23, -4.9e-324, std::numeric_limits<double>::max()}) {
    double back = 0;
    ASSERT_TRUE(parse_finite_double(number_text(x), &back)) << number_text(x);
    EXPECT_EQ(back, x) << number_text(x);
  }
  std::string s = "a=";
  append_number(&s, 2.5);
  EXPECT_EQ(s, "a=2.5");
}

TEST(Text, NumberListsNameTheFieldAndWhatWasExpected) {
  EXPECT_EQ(parse_number_list("0, 0.1,0.2", "errors"), (std::vector<double>{0, 0.1, 0.2}));
  EXPECT_EQ(parse_number_list("0.5:1.4:0.1", "sweep", 3, "", ':'), (std::vector<double>{0.5, 1.4, 0.1}));
  auto error_of = [](const std::string& text, int count) {
    try {
      parse_number_list(text, "settings", count);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "settings");
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("1,2,x", -1), "settings: expected numbers separated by ',', got '1,2,x'");
  EXPECT_EQ(error_of("1,2,", -1), "settings: expected numbers separated by ',', got '1,2,'");
  EXPECT_EQ(error_of("", -1), "settings: expected numbers separated by ',', got ''");
  EXPECT_EQ(error_of("1,2,3", 4), "settings: expected 4 numbers separated by ',', got '1,2,3'");
  EXPECT_EQ(error_of("1,2,3,4", 4), "");
}

TEST(Text, SplitListTrimsAndKeepsEmptyItems) {
  EXPECT_EQ(split_list(" front ,left,,top"), (std::vector<std::string>{"front", "left", "", "top"}));
  EXPECT_EQ(split_list(""), (std::vector<std::string>{""}));
  EXPECT_EQ(trim(" \tx \r"), "x");
}

TEST(Text, ReadingAMissingFileSaysWhich) {
  const InputError e = test::expect_input_error([&] { read_text_file("/nonexistent/x.json"); });
  EXPECT_EQ(e.file(), "/nonexistent/x.json");
  EXPECT_EQ(e.line(), 0);
}

}  // namespace
}  // namespace dome
