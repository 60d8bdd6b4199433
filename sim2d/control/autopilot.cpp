#include "sim2d/control/autopilot.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dome::sim::control {
namespace {

// Curvature of the arc from `pose` through the point `target` (pure pursuit).
double pursuit_curvature(const Pose2& pose, Vec2 target) {
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const Vec2 d{target.x - pose.x, target.y - pose.y};
  const double x = c * d.x + s * d.y, y = -s * d.x + c * d.y;  // chair frame
  const double l2 = x * x + y * y;
  return l2 > 1e-9 ? 2 * y / l2 : 0;
}

}  // namespace

double PathTracker::update(const Pose2& pose) {
  const double s = path_->project({pose.x, pose.y}, s_);
  s_ = std::max(s_, s);  // progress only grows: reversing to recover does not undo it
  return s_;
}

ContinuousAutopilot::ContinuousAutopilot(const Path& path, const AutopilotOptions& options)
    : options_(options), tracker_(path, options) {}

Signal ContinuousAutopilot::update(const Pose2& pose) {
  const double s = tracker_.update(pose);
  if (tracker_.finished()) return {};
  const Path& path = tracker_.path();
  const double kappa = pursuit_curvature(pose, path.at(s + options_.lookahead_m));
  // Slow in bends (lateral acceleration v^2 kappa), and when far off the path heading.
  const double v_scale = options_.top_speed_m_s * options_.speed_scale;
  double m = options_.cruise_pct;
  if (std::abs(kappa) > 1e-6) {
    const double v_bend = std::sqrt(options_.max_lateral_accel_m_s2 / std::abs(kappa));
    m = std::min(m, 100 * v_bend / std::max(v_scale, 1e-9));
  }
  m = std::max(m, 10.0);
  const double half = 0.5 * kappa * options_.track_m;  // wheel speeds v (1 -+ kappa b / 2)
  Signal out{m * (1 - half), m * (1 + half)};
  // Keep the turn, give up speed: scale into [-100, 100] and |L-R| into the joystick's 40.
  const double big = std::max(std::abs(out.left), std::abs(out.right));
  if (big > 100) out = {out.left * 100 / big, out.right * 100 / big};
  return {options_.speed_scale * out.left, options_.speed_scale * out.right};
}

DiscreteAutopilot::DiscreteAutopilot(const Path& path, const ClearanceMap* room, const AutopilotOptions& options)
    : options_(options), tracker_(path, options), room_(room && !room->empty() ? room : nullptr) {
  if (!room_) return;
  // Room along the path, then "tight" from 2 m before a tight spot to 0.5 m after it.
  const size_t n = static_cast<size_t>(path.length() / 0.1) + 1;
  std::vector<float> room_along(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = path.at(0.1 * i), t = path.tangent(0.1 * i);
    room_along[i] = static_cast<float>(room_->body({p.x, p.y, std::atan2(t.y, t.x)}));
  }
  tight_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (room_along[i] >= options_.tight_clearance_m) continue;
    for (size_t j = i >= 20 ? i - 20 : 0; j < std::min(n, i + 6); ++j) tight_[j] = 1;
  }
}

double DiscreteAutopilot::rollout(Pose2 p, const Signal& first, double first_s, const Signal& then) const {
  const double dt = 0.2;  // coarse: the model is only a unicycle anyway
  const double k = options_.speed_scale * options_.top_speed_m_s / 100;
  const Path& path = tracker_.path();
  double s = tracker_.progress();
  const double s0 = s;
  double cost = 0;
  const int steps = static_cast<int>(std::lround(options_.horizon_s / dt));
  for (int i = 1; i <= steps; ++i) {
    const Signal& u = i * dt <= first_s ? first : then;
    const double v = k * u.mean();
    const double w = k * (u.right - u.left) / options_.track_m;
    p.heading += w * dt;
    p.x += v * std::cos(p.heading) * dt;
    p.y += v * std::sin(p.heading) * dt;
    s = path.project({p.x, p.y}, s, 0.5, 0.8);
    const double e = path.lateral({p.x, p.y}, s);
    const Vec2 t = path.tangent(s + 0.3);
    const double he = wrap_angle(p.heading - std::atan2(t.y, t.x));
    cost += (e * e + 0.3 * he * he) * dt;
    if (room_) {
      const double room = room_->body(p);
      if (room < 0.01) return cost + 10.0 * (steps - i + 1) / steps;  // a collision: the sooner, the worse
      const double short_by = std::max(0.0, options_.wanted_clearance_m - room);
      cost += 400 * short_by * short_by * dt;
    }
  }
  // Aim for the cruise speed: reward progress up to it.
  const size_t at = static_cast<size_t>(std::max(0.0, s0) / 0.1);
  const bool tight = at < tight_.size() && tight_[at] > 0;
  const double want = k * (tight ? options_.tight_cruise_pct : options_.discrete_cruise_pct) * options_.horizon_s;
  const double shortfall = std::max(0.0, want - (s - s0)) / std::max(want, 1e-9);
  return cost + 2 * shortfall * shortfall;
}

std::optional<Command> DiscreteAutopilot::choose(const Pose2& pose, const DiscreteController& fsm) const {
  if (tracker_.finished()) return fsm.internal() == Signal{} ? std::nullopt : std::optional(Command::kStop);
  const double interval = std::min(options_.command_interval_s, options_.horizon_s);
  auto best_after = [&](const DiscreteController& c) {
    double best = rollout(pose, c.output(), options_.horizon_s, c.output());
    for (Command next : {Command::kForward, Command::kReverse, Command::kLeft, Command::kRight}) {
      const auto t = c.preview(next);
      if (!t.accepted) continue;
      best = std::min(best, rollout(pose, c.output(), interval, c.layer2(t.internal)));
    }
    return best;
  };
  const double keep = best_after(fsm);
  double best = keep - options_.hysteresis;
  std::optional<Command> choice;
  for (Command c : {Command::kForward, Command::kReverse, Command::kLeft, Command::kRight}) {
    DiscreteController next = fsm;
    if (!next.apply(c)) continue;
    const double cost = best_after(next);  // the command acts now, its follow-up one interval later
    if (cost < best) {
      best = cost;
      choice = c;
    }
  }
  return choice;
}

}  // namespace dome::sim::control
