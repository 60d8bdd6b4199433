// Every options struct of sim2d validates itself and names the field it rejects.
#include <cmath>

#include "sim2d/chair_params.h"
#include "sim2d/control/autopilot.h"
#include "sim2d/control/bci_channel.h"
#include "sim2d/control/joystick.h"
#include "sim2d/control/path.h"
#include "sim2d/metrics.h"
#include "sim2d/net/control_session.h"
#include "sim2d/occupant.h"
#include "sim2d/simulation.h"
#include "sim2d/statics.h"
#include "sim2d/study/study.h"
#include "tests/input_error_check.h"

namespace dome::sim {
namespace {

using test::expect_defaults_valid;
using test::expect_rejects;
const double kNaN = std::nan("");

TEST(Sim2dOptions, DefaultsAreValid) {
  expect_defaults_valid<SimOptions>();
  expect_defaults_valid<ChairParams>();
  expect_defaults_valid<MetricsOptions>();
  expect_defaults_valid<StaticsInput>();
  expect_defaults_valid<OccupantOptions>();
  expect_defaults_valid<control::JoystickOptions>();
  expect_defaults_valid<control::PathOptions>();
  expect_defaults_valid<control::AutopilotOptions>();
  expect_defaults_valid<control::BciOptions>();
  expect_defaults_valid<study::DriveOptions>();
  expect_defaults_valid<study::StudyOptions>();
  expect_defaults_valid<study::StudyGrid>();
  expect_defaults_valid<net::TcpServerOptions>();
  expect_defaults_valid<net::ControlSessionOptions>();
}

TEST(Sim2dOptions, BadValuesNameTheirField) {
  expect_rejects<SimOptions>([](auto& o) { o.dt = 0.1; }, "dt");
  expect_rejects<SimOptions>([](auto& o) { o.dt = kNaN; }, "dt");
  expect_rejects<ChairParams>([](auto& o) { o.mass_kg = -1; }, "mass_kg");
  expect_rejects<MetricsOptions>([](auto& o) { o.fft_points = 1000; }, "fft_points");
  expect_rejects<MetricsOptions>([](auto& o) { o.map_cell_m = kNaN; }, "map_cell_m");
  expect_rejects<StaticsInput>([](auto& o) { o.torque_nm = 0; }, "torque_nm");
  expect_rejects<OccupantOptions>([](auto& o) { o.height_m = kNaN; }, "height_m");
  expect_rejects<control::JoystickOptions>([](auto& o) { o.speed_scale = 1.5; }, "speed_scale");
  expect_rejects<control::PathOptions>([](auto& o) { o.spacing_m = 0; }, "spacing_m");
  expect_rejects<control::AutopilotOptions>([](auto& o) { o.speed_scale = 0; }, "speed_scale");
  expect_rejects<control::AutopilotOptions>([](auto& o) { o.delay_s = -1; }, "delay_s");
  expect_rejects<control::BciOptions>([](auto& o) { o.error_rate = 2; }, "error_rate");
  expect_rejects<study::DriveOptions>([](auto& o) { o.stall_s = 0; }, "stall_s");
  expect_rejects<study::DriveOptions>([](auto& o) { o.bci.delay_s = kNaN; }, "delay_s");
  expect_rejects<study::StudyOptions>([](auto& o) { o.threads = -1; }, "threads");
  expect_rejects<net::TcpServerOptions>([](auto& o) { o.max_clients = 0; }, "max_clients");
  expect_rejects<net::ControlSessionOptions>([](auto& o) { o.sen_rate_hz = -1; }, "sen_rate_hz");
  // 4 x 4 x 1 cells of 6251 runs: 100 016, over the cap (hours of CPU).
  expect_rejects<study::StudyGrid>([](auto& o) { o.runs_per_cell = 6251; }, "runs_per_cell");
  EXPECT_EQ(test::rejected_field([] {
              study::StudyGrid g;
              g.runs_per_cell = 6250;  // exactly 100 000
              return g;
            }()),
            "");
}

TEST(Sim2dOptions, DurationsAreCappedInSteps) {
  const SimOptions o;  // dt = 1/200 s
  EXPECT_NO_THROW(o.check_duration(0));
  EXPECT_NO_THROW(o.check_duration(5e5));  // 1e8 steps
  for (double bad : {5.0001e5, -1.0, kNaN, 1e300})
    EXPECT_EQ(test::expect_input_error([&] { o.check_duration(bad); }).field(), "duration_s") << bad;
}

}  // namespace
}  // namespace dome::sim
