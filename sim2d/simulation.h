#pragma once
// The simulation: a World plus a Chair in one Box2D world, advanced by step()
// in fixed time steps. Control is a ControlSignal (SPEC §10: percent of top
// wheel speed per driven wheel); controllers, the TCP server, logging and
// rendering read state() and touches(), never reach into Box2D.
//
//   Simulation sim(builtin_world("hall"), thesis_chair(), world.start());
//   sim.set_control({50, 50});
//   for (int i = 0; i < 200; ++i) sim.step();   // one second at the default dt
//   sim.state().pose ...
//
// Runs are deterministic: the same world, chair, options, start and control
// sequence give the same states bit for bit.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim2d/chair_params.h"
#include "sim2d/pose.h"
#include "sim2d/world.h"

namespace dome::sim {

struct ControlSignal {
  double left_pct = 0, right_pct = 0;  // SPEC §10: (100, 100) full forward; clamped to [-100, 100]
};

// A contact that began during the last step: time, where (the contact point
// in the world), and the name of the wall or obstacle touched.
struct TouchEvent {
  double t = 0;
  double x = 0, y = 0;
  std::string object;
};

struct ChairState {
  double t = 0;      // seconds since start/reset
  Pose2 pose;        // the chair frame's origin (midway between the driven wheels) and heading
  double v = 0;      // forward speed of that origin, m/s
  double omega = 0;  // yaw rate, rad/s
  double castor_left_rad = 0,
         castor_right_rad = 0;  // castor angle to the chair's x axis; 0 = trailing forward travel
  ControlSignal control;        // the signal being applied
};

struct SimOptions {
  double dt = 1.0 / 200;        // fixed time step, s
  int velocity_iterations = 8;  // Box2D solver iterations
  int position_iterations = 3;
  int tyre_iterations = 4;  // passes of the tyre-friction solver per step
  uint64_t seed = 1;        // picks the sign of the castor asymmetry and the castors' scatter
  double touch_debounce_s =
      0.25;  // a contact with the same object that ends and resumes within this is one touch

  // Throws InputError naming the field: dt in (0, 0.05] s (coarser steps
  // make the castors and tyres unstable), iterations >= 1, debounce >= 0.
  void validate() const;

  // The longest run a duration may ask for, in steps of dt: 1e8 steps are
  // almost six days of simulated time at 200 Hz, and minutes of wall time.
  static constexpr double kMaxSteps = 1e8;
  // Throws InputError (field "duration_s") unless duration_s is finite,
  // >= 0 and no more than kMaxSteps steps of dt.
  void check_duration(double duration_s) const;
};

class Chair;  // Box2D bodies of the chair (sim2d/chair.h)

class Simulation {
 public:
  // Throws InputError for an invalid chair or world, or a start outside the
  // world's bounds. The chair starts at rest with its castors trailing.
  Simulation(const World& world, const ChairParams& chair, const Pose2& start,
             const SimOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void set_control(const ControlSignal& control);
  // Advances one fixed dt.
  void step();
  const ChairState& state() const { return state_; }
  // Touches that began during the last step.
  const std::vector<TouchEvent>& touches() const { return touches_; }
  // Every touch since the start (or the last reset).
  size_t touch_count() const { return touch_count_; }
  // Back to rest at `start` (castors trailing), time 0.
  void reset(const Pose2& start);

  const World& world() const { return world_; }
  const ChairParams& chair_params() const { return params_; }
  const SimOptions& options() const { return options_; }

  // Set the castors' angles (radians, 0 = trailing forward travel) — for
  // experiments such as starting with the castors sideways.
  void set_castor_angles(double left_rad, double right_rad);
  // Names of what the chassis is touching now.
  std::vector<std::string> touching() const;

 private:
  struct Physics;
  void build(const Pose2& start);
  void update_state();

  World world_;
  ChairParams params_;
  SimOptions options_;
  std::unique_ptr<Physics> physics_;
  ChairState state_;
  ControlSignal control_;
  std::vector<TouchEvent> touches_;
  size_t touch_count_ = 0;
};

}  // namespace dome::sim
