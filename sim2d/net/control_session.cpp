#include "sim2d/net/control_session.h"

#include <cmath>

#include "projection/core/error.h"

namespace dome::sim::net {

void ControlSessionOptions::validate() const {
  if (!(sen_rate_hz >= 0) || !std::isfinite(sen_rate_hz))
    throw InputError("", 0, "sen_rate_hz", "must be >= 0 (0: never)");
  server.validate();
}

ControlSession::ControlSession(const ControlSessionOptions& options)
    : options_(options), server_(options.server) {
  options_.validate();
  received_.reserve(1024);
}

void ControlSession::poll(double t) {
  received_.clear();
  server_.poll(&received_);
  for (const Received& r : received_) {
    const ClientMessage& m = r.message;
    switch (m.kind) {
      case ClientMessage::Kind::kDrive:
        signal_ = {100 * m.left, 100 * m.right};  // normalised -> percent (SPEC §10)
        break;
      case ClientMessage::Kind::kCommand:
        fsm_.apply(m.command);
        commands_.push_back(m.command);
        signal_ = fsm_.output();
        server_.send(r.client, format_sta(t, state_name(fsm_.state()), signal_.left, signal_.right));
        break;
      case ClientMessage::Kind::kReset:
        fsm_.reset();
        signal_ = {};
        reset_ = m.start;
        break;
    }
    ++applied_[r.client];
    ++applied_total_;
  }
}

std::optional<std::string> ControlSession::take_reset() {
  std::optional<std::string> r;
  r.swap(reset_);
  return r;
}

std::vector<control::Command> ControlSession::take_commands() {
  std::vector<control::Command> c;
  c.swap(commands_);
  return c;
}

void ControlSession::publish(double t, double x, double y, double yaw) {
  if (options_.sen_rate_hz <= 0 || t - last_sen_ < 1.0 / options_.sen_rate_hz - 1e-9) return;
  last_sen_ = t;
  if (server_.client_count() == 0) return;
  server_.broadcast(format_sen(t, x, y, yaw));
  server_.broadcast(format_sta(t, state_name(fsm_.state()), signal_.left, signal_.right));
}

void ControlSession::touch(double t, double x, double y, const std::string& object) {
  server_.broadcast(format_touch(t, x, y, object));
}

}  // namespace dome::sim::net
