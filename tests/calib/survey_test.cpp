// Angle parsing and survey validation (calib/survey.h).
#include "calib/survey.h"

#include <gtest/gtest.h>

namespace dome {
namespace {

TEST(ParseAngle, DecimalAndDms) {
  EXPECT_DOUBLE_EQ(*parse_angle_deg("12.5"), 12.5);
  EXPECT_DOUBLE_EQ(*parse_angle_deg(" -3e-1 "), -0.3);
  EXPECT_NEAR(*parse_angle_deg("12\xC2\xB0" "30'15.5\""), 12.0 + 30.0 / 60 + 15.5 / 3600, 1e-12);
  EXPECT_NEAR(*parse_angle_deg("12:30:15.5"), 12.0 + 30.0 / 60 + 15.5 / 3600, 1e-12);
  EXPECT_NEAR(*parse_angle_deg("-0\xC2\xB0" "05'42\""), -(5.0 / 60 + 42.0 / 3600), 1e-12);  // thesis: 0°5'42"
  EXPECT_NEAR(*parse_angle_deg("12\xC2\xB0" "30'"), 12.5, 1e-12);
  EXPECT_FALSE(parse_angle_deg("abc"));
  EXPECT_FALSE(parse_angle_deg("12:60:00"));
  EXPECT_FALSE(parse_angle_deg("12:30:60"));
  EXPECT_FALSE(parse_angle_deg("12.5:30"));
  EXPECT_FALSE(parse_angle_deg("nan"));
  EXPECT_FALSE(parse_angle_deg(""));
}

TEST(ParseAngle, FormatRoundTrips) {
  for (double d : {0.0, 12.3456789, -0.0951, 359.99999, -179.5}) {
    EXPECT_NEAR(*parse_angle_deg(format_dms(d, 2)), d, 0.005 / 3600 + 1e-12) << format_dms(d, 2);
  }
  EXPECT_EQ(format_dms(0.5, 1), "0\xC2\xB0" "30'00.0\"");
  EXPECT_EQ(format_dms(59.0 / 60 + 59.96 / 3600, 1), "1\xC2\xB0" "00'00.0\"");  // no 60.0"
}

}  // namespace
}  // namespace dome
