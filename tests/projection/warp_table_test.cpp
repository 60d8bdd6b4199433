// The warp table: pixel -> face texel, checked against an independent
// evaluation of the sweet-spot map and against cv::convertMaps.
#include "projection/warp_table.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "projection/angles.h"
#include "projection/core/error.h"

namespace dome {
namespace {

const SweetSpotSettings kThesis{0.43, -0.28, 0.0, -0.6};

TEST(WarpTable, LooksUpTheViewDirection) {
  const SweetSpotViewMap view(FrameGeometry{}, kThesis);
  const WarpTable t = WarpTable::build(view, 256);
  EXPECT_EQ(t.width(), 1024);
  EXPECT_EQ(t.height(), 768);
  size_t drawn = 0;
  double worst = 0;
  for (int y = 0; y < 768; y += 3) {
    for (int x = 0; x < 1024; x += 3) {
      const auto want = view.view_from_pixel({x + 0.5, y + 0.5});
      const auto got = t.lookup(x, y);
      ASSERT_EQ(want.has_value(), got.has_value()) << x << "," << y;
      if (!want) continue;
      ++drawn;
      // Float atlas coordinates: about 1/2000 texel of rounding.
      worst = std::max(worst, angle_between(*want, direction_from_face(got->face, got->x, got->y, 256)));
    }
  }
  EXPECT_GT(drawn, 40000u);
  EXPECT_LT(worst, 2e-6);
  // Drawn pixels: the part of the image circle inside the frame, which is
  // pi r^2 minus the segment cut off below y = 768 (a chord 256 px from the
  // centre): r^2 (pi - (theta - sin theta)/2) with theta = 2 acos(1/2).
  const double theta = 2.0 * std::acos(0.5);
  const double area = 512.0 * 512.0 * (kPi - 0.5 * (theta - std::sin(theta)));
  EXPECT_NEAR(static_cast<double>(t.drawn_pixels()), area, 0.002 * area);
}

TEST(WarpTable, FixedPointMapsAreWhatConvertMapsMakes) {
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{0.2, 0.1, -0.1, -0.3});
  const WarpTable t = WarpTable::build(view, 512);
  cv::Mat m1, m2;
  cv::convertMaps(t.atlas_xy(), cv::noArray(), m1, m2, CV_16SC2, false);
  // We round the double coordinates, convertMaps the float ones: the two
  // may differ only where a coordinate sits on a 1/64-texel rounding edge.
  size_t differ = 0;
  int worst = 0;
  for (int y = 0; y < t.height(); ++y) {
    for (int x = 0; x < t.width(); ++x) {
      // Positions in 1/32 texel.
      const cv::Vec2s a = m1.at<cv::Vec2s>(y, x), b = t.bilinear_xy().at<cv::Vec2s>(y, x);
      const int fa = m2.at<uint16_t>(y, x), fb = t.bilinear_frac().at<uint16_t>(y, x);
      const int dx = (a[0] * 32 + (fa & 31)) - (b[0] * 32 + (fb & 31));
      const int dy = (a[1] * 32 + (fa >> 5)) - (b[1] * 32 + (fb >> 5));
      differ += dx != 0 || dy != 0;
      worst = std::max({worst, std::abs(dx), std::abs(dy)});
    }
  }
  EXPECT_LT(differ, 1600u);  // 0.2 % of 786 432
  EXPECT_LE(worst, 1);
  cv::Mat n1, n2;
  cv::convertMaps(t.atlas_xy(), cv::noArray(), n1, n2, CV_16SC2, true);
  EXPECT_LT(cv::norm(n1, t.nearest_xy(), cv::NORM_L1), 200.0);
}

TEST(WarpTable, SameTableOnOneThreadAndMany) {
  const SweetSpotViewMap view(FrameGeometry{}, kThesis);
  const WarpTable a = WarpTable::build(view, 128, 1), b = WarpTable::build(view, 128, 2);
  EXPECT_EQ(cv::norm(a.atlas_xy(), b.atlas_xy(), cv::NORM_INF), 0.0);
  EXPECT_EQ(a.drawn_pixels(), b.drawn_pixels());
}

TEST(WarpTable, OutsideTheCircleIsBackground) {
  const SweetSpotViewMap view(FrameGeometry{}, SweetSpotSettings{});
  const WarpTable t = WarpTable::build(view, 64);
  EXPECT_FALSE(t.lookup(0, 0));       // frame corner, outside the circle
  EXPECT_FALSE(t.lookup(1023, 700));  // bottom right
  ASSERT_TRUE(t.lookup(511, 511));    // centre: straight ahead, front face centre
  EXPECT_EQ(t.lookup(511, 511)->face, Face::kFront);
  EXPECT_NEAR(t.lookup(511, 511)->x, 32.0, 0.1);
  EXPECT_EQ(t.lookup(512, 3)->face, Face::kTop);  // top of the circle: straight up
  EXPECT_THROW(WarpTable::build(view, 0), InputError);
}

}  // namespace
}  // namespace dome
