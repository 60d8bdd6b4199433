// The BCI study runner: grid order, determinism across thread counts, and
// completion falling with the error rate, on a short lane so it runs fast.
#include <gtest/gtest.h>

#include "sim2d/control/input_error.h"
#include "sim2d/study/study.h"

namespace dome::sim::study {
namespace {

// A 2 m wide, 14 m long lane with a cone beside the centre line.
World lane() {
  World w;
  w.name = "lane";
  w.min = {0, 0};
  w.max = {16, 4};
  w.walls = {{"south", {{0, 1}, {16, 1}}, false}, {"north", {{0, 3}, {16, 3}}, false},
             {"west", {{0, 1}, {0, 3}}, false}, {"east", {{16, 1}, {16, 3}}, false}};
  Obstacle cone;
  cone.name = "cone";
  cone.centre = {8, 2.5};
  cone.radius = 0.15;
  w.obstacles = {cone};
  w.starts = {{"default", {1.0, 2.0, 0}}};
  w.default_start = "default";
  for (int i = 0; i <= 28; ++i) w.centre_line.push_back({0.5 + 0.5 * i, 2.0});
  return w;
}

StudyGrid small_grid() {
  StudyGrid g;
  g.error_rates = {0, 1};
  g.delays_s = {0, 1};
  g.speed_scales = {0.5};
  g.runs_per_cell = 2;
  g.min_interval_s = 1;
  return g;
}

TEST(Study, RunsEveryCellInGridOrderAndIsDeterministic) {
  StudyOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.drive.timeout_s = two.drive.timeout_s = 80;
  const auto a = run_study(lane(), thesis_chair(), small_grid(), one);
  const auto b = run_study(lane(), thesis_chair(), small_grid(), two);
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a[0].error_rate, 0);
  EXPECT_EQ(a[2].error_rate, 1);
  EXPECT_EQ(a[4].delay_s, 1);
  EXPECT_EQ(a[1].run, 1);
  EXPECT_EQ(a[1].seed, 2u);
  EXPECT_EQ(runs_csv(a), runs_csv(b));  // same numbers whatever the thread count
  // Error-free, undelayed runs complete without collision; always-wrong runs
  // do not complete.
  for (const auto& r : a) {
    if (r.error_rate == 0 && r.delay_s == 0) {
      EXPECT_TRUE(r.result.completed) << r.delay_s << " " << r.run;
      EXPECT_EQ(r.result.collisions, 0u);
    } else if (r.error_rate == 1) {
      EXPECT_FALSE(r.result.completed);
      EXPECT_EQ(r.result.corrupted, r.result.commands);
    }
  }
  const auto cells = summarise(a);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0].completion, 1.0);
  EXPECT_EQ(cells[1].completion, 0.0);
  EXPECT_EQ(cells[0].runs, 2);
  EXPECT_TRUE(std::isnan(cells[1].mean_time_s));
  const std::string csv = cells_csv(cells);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "error_rate,delay_s,speed_scale,runs,completion,mean_time_s,mean_collisions,mean_centre_distance_m,"
            "mean_progress");
  EXPECT_NE(csv.find("\n1,0,0.5,2,0,nan,"), std::string::npos) << csv;
}

TEST(Study, GridOutOfRangeNamesTheField) {
  StudyGrid g = small_grid();
  g.error_rates = {0, 1.5};
  try {
    validate(g);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "error_rates[1]");
  }
  g = small_grid();
  g.delays_s = {-1};
  EXPECT_THROW(validate(g), InputError);
  g = small_grid();
  g.speed_scales = {0};
  EXPECT_THROW(validate(g), InputError);
  g = small_grid();
  g.error_rates = {};
  EXPECT_THROW(validate(g), InputError);
}

}  // namespace
}  // namespace dome::sim::study
