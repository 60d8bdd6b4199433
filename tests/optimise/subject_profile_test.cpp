// Subject profiles survive a save and a load; bad files name the field.
#include "optimise/subject_profile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "projection/error.h"

namespace dome {
namespace {

TEST(SubjectProfile, RoundTrips) {
  SubjectProfile p;
  p.name = "subject 7";
  p.eye_level_m = 1.13;
  p.eye_distance_m = 0.27;
  p.lens_file = "lens.json";
  p.setup = "low";
  p.settings = {0.56, -0.15, -0.08, -0.45};
  p.settings_full = {0.5612345678901234, -0.1487, -0.0791, -0.4466};
  p.mean_error_rad = 0.0123;
  p.lost = 2;
  p.geometric_error_rad = 0.05;
  p.exact_error_rad = 0.001;
  const auto path = (std::filesystem::temp_directory_path() / "subject_profile_test.json").string();
  write_subject_profile(path, p);
  const SubjectProfile q = read_subject_profile(path);
  EXPECT_EQ(q.name, p.name);
  EXPECT_EQ(q.eye_level_m, p.eye_level_m);
  EXPECT_EQ(q.setup, "low");
  EXPECT_FALSE(q.mount);
  EXPECT_EQ(q.settings_full.ey, p.settings_full.ey);  // bit for bit
  EXPECT_EQ(q.lost, 2);

  p.mount = MountReadings{0.4, 0.05, 3.5};
  write_subject_profile(path, p);
  const SubjectProfile m = read_subject_profile(path);
  ASSERT_TRUE(m.mount);
  EXPECT_EQ(m.mount->pitch_deg, 3.5);

  nlohmann::json j = to_json(p);
  j["version"] = 9;
  std::ofstream(path) << j.dump();
  try {
    read_subject_profile(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "version");
  }
  j = to_json(p);
  j["settings"].erase("LZ");
  std::ofstream(path) << j.dump();
  EXPECT_THROW(read_subject_profile(path), InputError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dome
