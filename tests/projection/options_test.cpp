// Every options struct of projection validates itself and names the field it rejects.
#include <cmath>

#include "projection/dome_profile.h"
#include "projection/frame_geometry.h"
#include "projection/stitcher.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

using test::expect_defaults_valid;
using test::expect_rejects;

TEST(ProjectionOptions, DefaultsAreValidAndBadValuesNameTheirField) {
  expect_defaults_valid<StitchOptions>();
  expect_defaults_valid<FrameGeometry>();
  expect_defaults_valid<DomeProfile>();
  expect_rejects<StitchOptions>([](auto& o) { o.threads = -2; }, "threads");
  expect_rejects<StitchOptions>([](auto& o) { o.background_rgba[3] = 300; }, "background");
  expect_rejects<FrameGeometry>([](auto& o) { o.width = 0; }, "width");
  expect_rejects<FrameGeometry>([](auto& o) { o.radius_px = std::nan(""); }, "circle_radius_px");
  expect_rejects<DomeProfile>([](auto& o) { o.rim_distance_m = 2.0; }, "rim_distance_m");
  expect_rejects<DomeProfile>([](auto& o) { o.lens_to_rim_offset_m = -1; }, "mount.lens_to_rim_offset_m");
}

}  // namespace
}  // namespace dome
