#pragma once
// One autopilot run along a world's path in the simulation: continuous
// signal, or discrete commands through the simulated BCI channel into the
// five-command controller. The unit of the BCI study (study.h), of the
// autopilot's acceptance tests and of `dome sim --autopilot`.

#include <functional>
#include <string>

#include "sim2d/chair_params.h"
#include "sim2d/control/autopilot.h"
#include "sim2d/control/bci_channel.h"
#include "sim2d/control/path.h"
#include "sim2d/simulation.h"
#include "sim2d/world.h"

namespace dome::sim::study {

struct DriveOptions {
  bool discrete = true;                 // false: continuous signal
  control::AutopilotOptions autopilot;  // speed_scale is the top speed
  control::BciOptions bci;              // discrete only; error-free by default
  double decision_period_s = 0.1;       // how often the driver may decide on a command
  bool driver_knows_delay = true;       // discrete: the autopilot plans bci.delay_s ahead (false: as if none)
  double timeout_s = 0;                 // 0: 1.6 x the path at the cruise speed, plus 60 s
  double stall_s = 45;                  // give up when progress is under 0.5 m for this long
  SimOptions sim;
  std::string start;  // the world's start ("" = default)

  // Throws InputError naming the field (its own, or the autopilot's, the
  // channel's or the simulation's).
  void validate() const;
};

struct DriveResult {
  bool completed = false;
  double time_s = 0;                  // to complete (or when given up)
  size_t collisions = 0;              // touches that began (Simulation::touch_count)
  double mean_centre_distance_m = 0;  // |distance from the centre line|, averaged over distance driven
  double progress_m = 0;              // along the path
  double path_length_m = 0;
  double distance_m = 0;  // driven
  size_t commands = 0;    // delivered to the controller
  size_t corrupted = 0;   // of those intended, how many the channel changed
  size_t steps = 0;
};

// Per step, for logs and the front end: state, controller state ("" for
// continuous), event ("" or "cmd:NAME").
using DriveObserver =
    std::function<void(const Simulation&, const std::string& state, const std::string& event)>;

// `centre` is the world's centre line as a Path, `path` the one to follow
// (control::plan_path), `room` the world's clearance map. Deterministic for the same inputs.
DriveResult drive_path(const World& world, const control::Path& path, const control::Path& centre,
                       const control::ClearanceMap& room, const ChairParams& chair,
                       const DriveOptions& options, const DriveObserver& observer = {});

}  // namespace dome::sim::study
