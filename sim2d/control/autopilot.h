#pragma once
// Objective-seeking drivers that know the world and follow its path (see
// path.h), for repeatable experiments such as the BCI study:
// - ContinuousAutopilot: pure pursuit of a look-ahead point, slowing in
//   bends, giving a continuous control signal.
// - DiscreteAutopilot: picks which of the five commands (or none) to give
//   the discrete controller next, by rolling a unicycle model forward for
//   each choice and the best follow-up after one command interval.
// Both work on the chair's pose only; neither knows of BCI errors or delay
// (that is what the study measures).

#include <optional>
#include <vector>

#include "sim2d/control/command.h"
#include "sim2d/control/discrete_controller.h"
#include "sim2d/control/path.h"
#include "sim2d/control/signal.h"

namespace dome::sim::control {

struct AutopilotOptions {
  double top_speed_m_s = 10.4167 * 0.16;  // chair speed at 100 % (SPEC §9: 6 km/h)
  double track_m = 0.56;                  // between the driven wheels
  double speed_scale = 1.0;   // the chair's speed scale: the signal sent is scale x the controller's
  double lookahead_m = 0.8;   // pure pursuit
  double cruise_pct = 100;    // continuous: mean signal on the straight
  double max_lateral_accel_m_s2 = 1.0;  // continuous: slows in bends to this
  double finish_margin_m = 1.5;         // done within this of the path's end (the track ends 0.5 m from a wall; the body reaches 0.95 m ahead)
  // Discrete:
  double discrete_cruise_pct = 50;     // the mean the chooser aims for (two FORWARDs)
  double command_interval_s = 1.0;     // expected time between commands (the follow-up step)
  double horizon_s = 3.0;              // rollout length
  double hysteresis = 0.02;            // a command must beat "no command" by this much cost
  double tight_clearance_m = 0.3;      // where the path has less room than this (doors, passages) ...
  double tight_cruise_pct = 25;        // ... aim for this mean instead (one REVERSE from 50)
  double wanted_clearance_m = 0.05;    // rollouts closer than this to walls and obstacles cost extra
};

// Progress along a path, kept from step to step.
class PathTracker {
 public:
  PathTracker(const Path& path, const AutopilotOptions& options) : path_(&path), options_(options) {}
  // Updates progress from the chair's pose; returns the arc length.
  double update(const Pose2& pose);
  double progress() const { return s_; }
  bool finished() const { return s_ >= path_->length() - options_.finish_margin_m; }
  const Path& path() const { return *path_; }
  void reset() { s_ = -1; }

 private:
  const Path* path_;
  AutopilotOptions options_;
  double s_ = -1;
};

class ContinuousAutopilot {
 public:
  ContinuousAutopilot(const Path& path, const AutopilotOptions& options = {});
  // The signal for the chair (speed scale applied), in percent.
  Signal update(const Pose2& pose);
  const PathTracker& tracker() const { return tracker_; }

 private:
  AutopilotOptions options_;
  PathTracker tracker_;
};

class DiscreteAutopilot {
 public:
  // `room` may be empty (then only the path counts); it must outlive this.
  DiscreteAutopilot(const Path& path, const ClearanceMap* room, const AutopilotOptions& options = {});
  // Call every step to keep track of progress.
  void observe(const Pose2& pose) { tracker_.update(pose); }
  // The command that best keeps the chair on the path from here, given the
  // controller as it is now; nullopt: better to leave it.
  std::optional<Command> choose(const Pose2& pose, const DiscreteController& fsm) const;
  const PathTracker& tracker() const { return tracker_; }

 private:
  double rollout(Pose2 pose, const Signal& first, double first_s, const Signal& then) const;
  AutopilotOptions options_;
  PathTracker tracker_;
  const ClearanceMap* room_ = nullptr;
  std::vector<float> tight_;  // per 0.1 m of path: 1 where the room is tight within the next 2 m
};

}  // namespace dome::sim::control
