#include "projection/dome_profile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "projection/core/error.h"
#include "projection/core/json.h"
#include "projection/frame_geometry.h"

namespace dome {
namespace {

TEST(DomeProfile, TableTwoPointOneMountOffsets) {
  const DomeProfile p;
  // Table 2.1: lens above the sphere centre = bar - 0.479; lens ahead of the
  // centre = 0.496 - rail.
  for (double bar : {0.3, 0.479, 0.6}) {
    for (double rail : {0.0, 0.1, 0.2}) {
      const Eigen::Vector3d lens = p.lens_from_mount(bar, rail);
      EXPECT_NEAR(lens.y(), bar - 0.479, 1e-15);
      EXPECT_NEAR(lens.z(), -(0.496 - rail), 1e-15);
      EXPECT_NEAR(lens.x(), 0.0, 0.0);
    }
  }
  EXPECT_NEAR(p.rim_plane_z_m(), -0.55, 0);
}

TEST(DomeProfile, EyeSitsBehindTheLens) {
  const DomeProfile p;
  const Eigen::Vector3d lens = p.lens_from_mount(0.479, 0.0);
  const Eigen::Vector3d eye = p.eye_from_level(1.2, lens, p.eye_behind_lens_m);
  // SPEC §6: EY = (eye level - 0.570)/R, EZ = -(0.496 - rail - 0.30)/R.
  const SweetSpotSettings s = p.settings_from_positions(eye, lens);
  EXPECT_NEAR(s.ey, 1.2 - 0.570, 1e-15);
  EXPECT_NEAR(s.ez, -(0.496 - 0.30), 1e-15);
  EXPECT_GT(s.ez, s.lz);
}

TEST(DomeProfile, ScreenIsAheadOfTheRim) {
  const DomeProfile p;
  EXPECT_TRUE(p.on_screen({0, 0, -1}));
  EXPECT_FALSE(p.on_screen({0, 0.8, -0.5}));
}

TEST(DomeProfile, JsonRoundTripAndErrors) {
  const DomeProfile p;
  const nlohmann::json j = to_json(p);
  const DomeProfile q = dome_profile_from_json(JsonDocument::from(j, "p.json").root());
  EXPECT_EQ(q.radius_m, p.radius_m);
  EXPECT_EQ(q.lens_to_rim_offset_m, p.lens_to_rim_offset_m);

  auto expect_error = [](nlohmann::json bad, const std::string& field) {
    try {
      dome_profile_from_json(JsonDocument::from(bad, "p.json").root());
      FAIL() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), "p.json");
    }
  };
  nlohmann::json missing = j;
  missing.erase("radius_m");
  expect_error(missing, "radius_m");
  nlohmann::json negative = j;
  negative["centre_height_m"] = -0.57;
  expect_error(negative, "centre_height_m");
  nlohmann::json mount = j;
  mount["mount"].erase("lens_to_rim_offset_m");
  expect_error(mount, "mount.lens_to_rim_offset_m");
  nlohmann::json text = j;
  text["eye_behind_lens_m"] = "0.3";
  expect_error(text, "eye_behind_lens_m");
  nlohmann::json rim = j;
  rim["rim_distance_m"] = 1.5;
  expect_error(rim, "rim_distance_m");
}

TEST(DomeProfile, CommittedDefaultMatchesCode) {
  const DomeProfile p = read_dome_profile(std::string(DOME_SOURCE_DIR) + "/testdata/visionstation.json");
  const DomeProfile d;
  EXPECT_EQ(to_json(p), to_json(d));
}

TEST(FrameGeometryJson, ReadsSurveyFrameBlock) {
  const auto j = nlohmann::json::parse(
      R"({"width": 1024, "height": 768, "circle_centre_px": [512, 512], "circle_radius_px": 512})");
  EXPECT_EQ(frame_geometry_from_json(JsonDocument::from(j, "s.json").root()), FrameGeometry{});
  auto bad = j;
  bad["circle_centre_px"] = {512};
  try {
    frame_geometry_from_json(
        JsonDocument::parse("{\n\"frame\": " + bad.dump() + "}", "s.json").root()["frame"]);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.json:2: frame.circle_centre_px: expected 2 numbers, got 1");
  }
}

}  // namespace
}  // namespace dome
