// Chair parameters: thesis defaults, JSON, presets and bad input.
#include "sim2d/chair_params.h"

#include <gtest/gtest.h>

#include "projection/core/error.h"
#include "projection/core/json.h"
#include "tests/input_error_check.h"

namespace dome::sim {
namespace {

std::string error_of(const std::string& text) {
  return test::error_of([&] { chair_from_json(JsonDocument::parse(text, "c.json").root()); });
}

TEST(ChairParams, ThesisDefaults) {
  const ChairParams p = thesis_chair();
  EXPECT_EQ(p.mass_kg, 124.9);           // SPEC §9
  EXPECT_EQ(p.yaw_inertia_kgm2, 8.345);  // eq. 3.5b
  EXPECT_EQ(p.com_x_m, 0.2313);
  EXPECT_NEAR(p.top_wheel_speed_rad_s * p.drive_wheel_radius_m * 3.6, 6, 1e-3);
  // Loads: moments about the driven axle.
  const WheelLoads l = wheel_loads(p);
  EXPECT_NEAR(2 * l.drive_n + 2 * l.castor_n, 124.9 * 9.81, 1e-9);
  EXPECT_NEAR(2 * l.castor_n * 0.45, 124.9 * 9.81 * 0.2313, 1e-9);
}

TEST(ChairParams, JsonRoundTripAndPreset) {
  const ChairParams f = front_wheel_drive_chair();
  const ChairParams back = chair_from_json(JsonDocument::from(to_json(f), "x").root());
  EXPECT_EQ(to_json(back), to_json(f));
  const std::string t = R"({"preset": "front-wheel-drive", "castor_trail_m": 0.04})";
  const ChairParams p = chair_from_json(JsonDocument::parse(t, "c.json").root());
  EXPECT_EQ(p.castor_x_m, -0.45);
  EXPECT_EQ(p.castor_trail_m, 0.04);
  EXPECT_GT(wheel_loads(p).castor_n, 0);
}

TEST(ChairParams, BadInputNamesFileLineAndField) {
  EXPECT_EQ(error_of("{\n  \"mass_kg\": -3\n}"), "c.json:2: mass_kg: must be positive, got -3");
  EXPECT_NE(error_of("{\n \"name\": \"x\",\n \"castor_trail_m\": -0.02\n}")
                .find("c.json:3: castor_trail_m: the castor's contact is ahead of its swivel axis"),
            std::string::npos);
  EXPECT_NE(error_of("{\"masss_kg\": 3}").find("c.json:1: masss_kg: unknown chair parameter"),
            std::string::npos);
  EXPECT_NE(error_of("{\"mass_kg\": \"heavy\"}").find("mass_kg: expected a number"), std::string::npos);
  EXPECT_NE(error_of("{\"com_x_m\": 0.6}").find("com_x_m: the centre of mass must lie between"),
            std::string::npos);
}

}  // namespace
}  // namespace dome::sim
