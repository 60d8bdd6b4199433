// The held-out pixels a calibration is judged on (calib/lens_evaluation.h).
#include "calib/lens_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/input_error_check.h"

namespace dome {
namespace {

TEST(HeldOutPixels, LieInTheCircleOffTheSurveyGrids) {
  const FrameGeometry frame;
  const auto pixels = held_out_pixels(frame, 64);
  // About the circle's area over the cell's, less what the frame's bottom cuts off.
  EXPECT_GT(pixels.size(), 150u);
  EXPECT_LT(pixels.size(), static_cast<size_t>(M_PI * 512 * 512 / (64 * 64)));
  for (const auto& p : pixels) {
    EXPECT_TRUE(frame.drawable(p));
    // A quarter of the spacing from grid 0 (offset 0) and from grid 1 (offset 1/2).
    const double fx = std::fmod(p.x() - frame.centre_x_px + 64 * 100, 64.0);
    EXPECT_DOUBLE_EQ(fx, 16.0);
  }
}

TEST(HeldOutPixels, ASpacingThatFindsNoPixelIsAnError) {
  // 0 pixels would be judged a perfect 0.0 mrad.
  EXPECT_EQ(test::expect_input_error([] { held_out_pixels(FrameGeometry{}, 100000); }).field(), "spacing_px");
  EXPECT_EQ(test::expect_input_error([] { held_out_pixels(FrameGeometry{}, 3); }).field(), "spacing_px");
  EXPECT_NE(test::error_of([] { held_out_pixels(FrameGeometry{}, 100000); }).find("512 px"),
            std::string::npos);
}

}  // namespace
}  // namespace dome
