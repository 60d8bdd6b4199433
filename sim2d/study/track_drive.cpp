#include "sim2d/study/track_drive.h"

#include <cmath>
#include <deque>
#include <vector>

#include "projection/core/checks.h"
#include "projection/core/error.h"
#include "sim2d/control/discrete_controller.h"

namespace dome::sim::study {

void DriveOptions::validate() const {
  require_positive(decision_period_s, "decision_period_s");
  require_non_negative(timeout_s, "timeout_s");
  require_positive(stall_s, "stall_s");
  autopilot.validate();
  bci.validate();
  sim.validate();
}

DriveResult drive_path(const World& world, const control::Path& path, const control::Path& centre,
                       const control::ClearanceMap& room, const ChairParams& chair, const DriveOptions& o,
                       const DriveObserver& observer) {
  o.validate();
  control::AutopilotOptions ao = o.autopilot;
  ao.top_speed_m_s = chair.top_wheel_speed_rad_s * chair.drive_wheel_radius_m;
  ao.track_m = chair.drive_track_m;
  ao.command_interval_s = std::max(o.bci.min_interval_s, o.decision_period_s);
  ao.delay_s = o.driver_knows_delay ? o.bci.delay_s : 0;

  Simulation sim(world, chair, world.start(o.start), o.sim);
  const double dt = sim.options().dt;
  const double cruise = o.discrete ? ao.discrete_cruise_pct : ao.cruise_pct;
  const double speed = std::max(1e-3, ao.top_speed_m_s * ao.speed_scale * cruise / 100);
  const double timeout = o.timeout_s > 0 ? o.timeout_s : 1.6 * path.length() / speed + 60;

  control::ContinuousAutopilot continuous(path, ao);
  control::DiscreteAutopilot discrete(path, &room, ao);
  control::DiscreteController fsm;
  control::BciChannel channel(o.bci);

  DriveResult r;
  r.path_length_m = path.length();
  double centre_s = -1, weighted = 0;
  double next_decision = 0, stall_mark_t = 0, stall_mark_s = 0;
  Vec2 last{sim.state().pose.x, sim.state().pose.y};
  std::string event;
  std::deque<control::InFlight> sent;  // intended, not yet delivered: due time (absolute) and command
  std::vector<control::InFlight> in_flight;
  const int decide_every = std::max(1, static_cast<int>(std::lround(o.decision_period_s / dt)));
  for (size_t step = 0;; ++step) {
    const ChairState& st = sim.state();
    const double t = st.t;
    event.clear();
    ControlSignal u;
    if (o.discrete) {
      discrete.observe(st.pose);
      discrete.observe_motion(t, st.v, st.omega, fsm.output());
      if (step % static_cast<size_t>(decide_every) == 0 && t >= next_decision - 1e-12 && channel.ready(t)) {
        in_flight.clear();
        for (const auto& f : sent) in_flight.push_back({f.due_in_s - t, f.command});
        if (const auto c = discrete.choose(st.pose, fsm, in_flight)) {
          if (channel.intend(t, *c)) sent.push_back({t + o.bci.delay_s, *c});
        }
        next_decision = t + o.decision_period_s;
      }
      while (const auto c = channel.deliver(t)) {
        fsm.apply(*c);
        if (!sent.empty()) sent.pop_front();  // the channel keeps the order: this was the oldest intention
        ++r.commands;
        event = std::string("cmd:") + control::command_name(*c);
      }
      const control::Signal out = fsm.output();
      u = {ao.speed_scale * out.left, ao.speed_scale * out.right};
    } else {
      const control::Signal s = continuous.update(st.pose);
      u = {s.left, s.right};
    }
    const control::PathTracker& tracker = o.discrete ? discrete.tracker() : continuous.tracker();
    r.progress_m = std::max(0.0, tracker.progress());
    if (tracker.finished()) {
      r.completed = true;
      break;
    }
    if (t > timeout) break;
    if (t - stall_mark_t > o.stall_s) {
      if (r.progress_m - stall_mark_s < 0.5) break;
      stall_mark_t = t;
      stall_mark_s = r.progress_m;
    }
    sim.set_control(u);
    sim.step();
    ++r.steps;
    const Vec2 p{sim.state().pose.x, sim.state().pose.y};
    const double ds = norm(p - last);
    last = p;
    centre_s = centre.project(p, centre_s, 1.0, 2.0);
    weighted += std::abs(centre.lateral(p, centre_s)) * ds;
    r.distance_m += ds;
    if (observer) observer(sim, o.discrete ? control::state_name(fsm.state()) : "", event);
  }
  r.time_s = sim.state().t;
  r.collisions = sim.touch_count();
  r.corrupted = channel.corrupted();
  r.mean_centre_distance_m = r.distance_m > 0 ? weighted / r.distance_m : 0;
  return r;
}

}  // namespace dome::sim::study
