// Every options struct of the front end validates itself and names the field it rejects.
#include "apps/drive/drive_session.h"
#include "apps/drive/headless.h"
#include "apps/drive/sdl_front_end.h"
#include "apps/render/world_renderer.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

using test::expect_defaults_valid;
using test::expect_rejects;

TEST(DriveOptions, DefaultsAreValidAndBadValuesNameTheirField) {
  expect_defaults_valid<drive::DriveOptions>();
  expect_defaults_valid<drive::HeadlessOptions>();
  expect_defaults_valid<drive::FrontEndOptions>();
  expect_defaults_valid<render::RenderOptions>();
  expect_rejects<drive::DriveOptions>([](auto& o) { o.eye_height_m = 3; }, "eye_height_m");
  expect_rejects<drive::DriveOptions>([](auto& o) { o.joystick.speed_scale = -1; }, "speed_scale");
  expect_rejects<drive::DriveOptions>([](auto& o) { o.display = drive::DisplayMode::kExact; }, "display");
  expect_rejects<drive::HeadlessOptions>([](auto& o) { o.frame_dt_s = 0; }, "frame_dt_s");
  expect_rejects<drive::HeadlessOptions>([](auto& o) { o.frames = 1000001; }, "frames");
  expect_rejects<drive::FrontEndOptions>([](auto& o) { o.screen = -1; }, "screen");
  expect_rejects<render::RenderOptions>([](auto& o) { o.face_px = 4; }, "face_px");
}

}  // namespace
}  // namespace dome
