// Reprojection of a reference frame: a direction-coded reference frame
// reprojected to settings s must decode to the inverse sweet-spot map's
// view direction, as a frame stitched directly with s does.
#include "projection/reproject.h"

#include <gtest/gtest.h>

#include "projection/angles.h"
#include "projection/core/error.h"
#include "projection/direction_code.h"

namespace dome {
namespace {

TEST(Reproject, DirectionCodedReferenceDecodesToTheViewDirection) {
  StitchOptions o;
  o.background_rgba = {0, 0, 0, 0};
  const FrameGeometry frame;
  const SweetSpotViewMap centre(frame, SweetSpotSettings{});
  CubeFaces faces = direction_faces(256);
  cv::Mat reference;
  Stitcher(WarpTable::build(centre, 256), o).stitch(faces, reference);

  for (const SweetSpotSettings s :
       {SweetSpotSettings{0.43, -0.28, 0, -0.6}, SweetSpotSettings{-0.5, 0.3, 0.4, -0.2}}) {
    const Reprojector rp(frame, s, o);
    cv::Mat out;
    rp.reproject(reference, out);
    const SweetSpotMap map(frame, s);
    double worst = 0;
    size_t checked = 0, background = 0;
    for (int y = 0; y < 768; y += 2) {
      for (int x = 0; x < 1024; x += 2) {
        const MappedPixel m = map.reference_from_frame({x + 0.5, y + 0.5});
        const auto got = decode_direction(out.at<cv::Vec<uint16_t, 4>>(y, x));
        const double rho = frame.normalised_from_pixel(m.pixel).norm();
        if (!m.visible || !frame.in_frame(m.pixel)) {
          EXPECT_FALSE(got) << x << "," << y;
          ++background;
          continue;
        }
        // Away from the edges of the reference frame's circle and frame,
        // where bilinear sampling blends with its background.
        if (rho > 1.0 - 2.0 / 512 || m.pixel.y() > 766 || m.pixel.y() < 2) continue;
        ASSERT_TRUE(got) << x << "," << y;
        const Eigen::Vector3d want = map.view_from_frame({x + 0.5, y + 0.5});
        worst = std::max(worst, angle_between(want, *got));
        ++checked;
      }
    }
    EXPECT_GT(checked, 30000u);
    EXPECT_GT(background, 10000u);
    // Stitch bound of the reference plus 1/32 px of remap rounding across a
    // reference pixel of (pi/2)/512 rad, and the corner allowance.
    const double bound = direction_code_bound(256, Interpolation::kBilinear) + 0.25 * 2.0 / 256 +
                         std::sqrt(2.0) / 64.0 * kHalfPi / 512.0;
    EXPECT_LT(worst, bound) << s.to_string();
  }
}

TEST(Reproject, ZeroSettingsIsTheIdentity) {
  cv::Mat ref(768, 1024, CV_8UC3);
  cv::randu(ref, 0, 255);
  const FrameGeometry frame;
  const Reprojector rp(frame, SweetSpotSettings{});
  cv::Mat out;
  rp.reproject(ref, out);
  // Inside the circle every pixel samples its own centre.
  for (int y = 10; y < 768; y += 37) {
    for (int x = 10; x < 1024; x += 41) {
      if (!frame.drawable({x + 0.5, y + 0.5})) continue;
      EXPECT_EQ(out.at<cv::Vec3b>(y, x), ref.at<cv::Vec3b>(y, x)) << x << "," << y;
    }
  }
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  cv::Mat small(100, 100, CV_8UC3);
  EXPECT_THROW(rp.reproject(small, out), InputError);
}

}  // namespace
}  // namespace dome
