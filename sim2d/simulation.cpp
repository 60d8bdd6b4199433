#include "sim2d/simulation.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "projection/core/error.h"
#include "projection/core/text.h"
#include "sim2d/chair.h"

namespace dome::sim {
namespace {

constexpr uintptr_t kChassisTag = 1;  // fixture tags: 1 = chassis, 2 + k = object k

b2Vec2 v2(Vec2 p) { return b2Vec2(static_cast<float>(p.x), static_cast<float>(p.y)); }

}  // namespace

// Box2D world, the chair and the contact bookkeeping.
struct Simulation::Physics : public b2ContactListener {
  b2World world{b2Vec2(0, 0)};  // planar: gravity acts through the wheel loads
  std::unique_ptr<Chair> chair;
  std::vector<std::string> object_names;  // by tag - 2
  std::vector<int> touching;              // fixture contacts per object
  std::vector<double> last_end;           // time the last contact with the object ended
  std::vector<TouchEvent> pending;
  double now = 0;
  double debounce = 0;

  static int object_of(b2Contact* c) {
    const uintptr_t a = c->GetFixtureA()->GetUserData().pointer, b = c->GetFixtureB()->GetUserData().pointer;
    if (a == kChassisTag && b >= 2) return static_cast<int>(b - 2);
    if (b == kChassisTag && a >= 2) return static_cast<int>(a - 2);
    return -1;
  }
  void BeginContact(b2Contact* c) override {
    const int k = object_of(c);
    if (k < 0) return;
    if (touching[k]++ > 0) return;
    if (now - last_end[k] < debounce) return;  // the same touch resumed
    b2WorldManifold m;
    c->GetWorldManifold(&m);
    const int n = c->GetManifold()->pointCount;
    b2Vec2 p = c->GetFixtureA()->GetBody()->GetPosition();
    if (n > 0) {
      p = m.points[0];
      if (n > 1) p = 0.5f * (m.points[0] + m.points[1]);
    }
    pending.push_back({now, p.x, p.y, object_names[k]});
  }
  void EndContact(b2Contact* c) override {
    const int k = object_of(c);
    if (k < 0) return;
    if (--touching[k] == 0) last_end[k] = now;
  }
};

void SimOptions::check_duration(double duration_s) const {
  if (!(duration_s >= 0) || !std::isfinite(duration_s))
    throw InputError("", 0, "duration_s", "must be a finite number of seconds >= 0");
  if (duration_s / dt > kMaxSteps) {
    throw InputError("", 0, "duration_s",
                     number_text(duration_s) + " s is more than 1e8 steps of " + number_text(dt) +
                         " s; simulate less at a time");
  }
}

void SimOptions::validate() const {
  if (!(dt > 0 && dt <= 0.05)) throw InputError("", 0, "dt", "must be in (0, 0.05] s");
  if (velocity_iterations < 1 || position_iterations < 1 || tyre_iterations < 1) {
    throw InputError("", 0, "velocity_iterations", "solver iterations must be at least 1");
  }
  if (!(touch_debounce_s >= 0) || !std::isfinite(touch_debounce_s)) {
    throw InputError("", 0, "touch_debounce_s", "must be a finite number of seconds >= 0");
  }
}

Simulation::Simulation(const World& world, const ChairParams& chair, const Pose2& start,
                       const SimOptions& options)
    : world_(world), params_(chair), options_(options) {
  params_.validate();
  world_.validate();
  options_.validate();
  build(start);
}

Simulation::~Simulation() = default;

void Simulation::build(const Pose2& start) {
  if (!world_.inside_bounds({start.x, start.y}))
    throw InputError("", 0, "start",
                     "the start (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                         ") is outside the world '" + world_.name + "'");
  physics_ = std::make_unique<Physics>();
  Physics& ph = *physics_;
  ph.world.SetContactListener(&ph);
  ph.debounce = options_.touch_debounce_s;
  b2BodyDef gd;
  b2Body* ground = ph.world.CreateBody(&gd);
  auto tag = [&](const std::string& name) {
    ph.object_names.push_back(name);
    return static_cast<uintptr_t>(ph.object_names.size() + 1);
  };
  for (const Wall& w : world_.walls) {
    const uintptr_t t = tag(w.name);
    const size_t n = w.points.size(), segs = w.closed ? n : n - 1;
    for (size_t i = 0; i < segs; ++i) {
      b2EdgeShape e;
      e.SetTwoSided(v2(w.points[i]), v2(w.points[(i + 1) % n]));
      b2FixtureDef fd;
      fd.shape = &e;
      fd.friction = 0.3f;
      fd.userData.pointer = t;
      ground->CreateFixture(&fd);
    }
  }
  for (const Obstacle& o : world_.obstacles) {
    const uintptr_t t = tag(o.name);
    b2FixtureDef fd;
    fd.friction = 0.3f;
    fd.userData.pointer = t;
    b2CircleShape c;
    b2PolygonShape p;
    if (o.is_circle) {
      c.m_p = v2(o.centre);
      c.m_radius = static_cast<float>(o.radius);
      fd.shape = &c;
    } else {
      std::vector<b2Vec2> pts;
      for (const auto& q : o.polygon) pts.push_back(v2(q));
      p.Set(pts.data(), static_cast<int32>(pts.size()));
      fd.shape = &p;
    }
    ground->CreateFixture(&fd);
  }
  ph.touching.assign(ph.object_names.size(), 0);
  ph.last_end.assign(ph.object_names.size(), -1e9);
  ph.chair = std::make_unique<Chair>(&ph.world, params_, start, options_.seed, kChassisTag);
  ph.chair->set_targets(control_.left_pct / 100, control_.right_pct / 100);
  touches_.clear();
  touch_count_ = 0;
  state_ = ChairState{};
  update_state();
}

void Simulation::set_control(const ControlSignal& control) {
  control_.left_pct = std::clamp(control.left_pct, -100.0, 100.0);
  control_.right_pct = std::clamp(control.right_pct, -100.0, 100.0);
  physics_->chair->set_targets(control_.left_pct / 100, control_.right_pct / 100);
}

void Simulation::step() {
  Physics& ph = *physics_;
  ph.pending.clear();
  ph.chair->apply_tyres(options_.dt, options_.tyre_iterations);
  state_.t += options_.dt;
  ph.now = state_.t;
  ph.world.Step(static_cast<float>(options_.dt), options_.velocity_iterations, options_.position_iterations);
  touches_.swap(ph.pending);
  touch_count_ += touches_.size();
  update_state();
}

void Simulation::update_state() {
  const Chair& c = *physics_->chair;
  state_.pose = c.pose();
  state_.v = c.forward_speed();
  state_.omega = c.yaw_rate();
  const auto a = c.castor_angles();
  state_.castor_left_rad = a[0];
  state_.castor_right_rad = a[1];
  state_.control = control_;
}

void Simulation::reset(const Pose2& start) {
  const ControlSignal keep{};
  control_ = keep;
  build(start);
}

void Simulation::set_castor_angles(double left_rad, double right_rad) {
  physics_->chair->set_castor_angles(left_rad, right_rad);
  update_state();
}

std::vector<std::string> Simulation::touching() const {
  std::vector<std::string> out;
  for (size_t k = 0; k < physics_->touching.size(); ++k)
    if (physics_->touching[k] > 0) out.push_back(physics_->object_names[k]);
  return out;
}

}  // namespace dome::sim
