#pragma once
// The SPEC §10 protocol's meaning on top of TcpServer, for a simulation loop
// that calls, once per tick:
//   session.poll(t);                  // read and apply client lines
//   sim.set_control(session.signal()) // percent of top speed
//   if (auto s = session.take_reset()) sim.reset(start named *s);
//   ... step ...
//   session.publish(t, x, y, yaw);    // SEN (and STA) at sen_rate_hz
//   session.touch(t, x, y, object);   // for each new collision
// DRIVE {Left l} {Right r} sets the signal to (100 l, 100 r) directly. CMD
// feeds the discrete controller (SPEC §10), whose output becomes the signal,
// and is answered with STA to the sender. The controller works on its own
// signal, so a CMD after DRIVEs acts on the machine's last state, not on
// the DRIVE values. RESET stops the chair and puts the machine in q0.
// The session knows nothing of the simulation, so it is tested without one.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim2d/control/discrete_controller.h"
#include "sim2d/net/tcp_server.h"

namespace dome::sim::net {

struct ControlSessionOptions {
  TcpServerOptions server;
  double sen_rate_hz = 10;  // SEN and STA to every client; 0: never

  // Throws InputError naming the field: the rate finite and >= 0, and the server's.
  void validate() const;
};

class ControlSession {
 public:
  explicit ControlSession(const ControlSessionOptions& options = {});

  // Accepts, reads and applies; never blocks.
  void poll(double t);
  // The signal to send to the chair, percent of top speed.
  const control::Signal& signal() const { return signal_; }
  // The start a client asked for ("" for the default), once.
  std::optional<std::string> take_reset();
  // SEN (and STA) to all clients when 1/sen_rate_hz has passed since the last.
  void publish(double t, double x, double y, double yaw);
  void touch(double t, double x, double y, const std::string& object);

  const control::DiscreteController& fsm() const { return fsm_; }
  TcpServer& server() { return server_; }
  const TcpServer& server() const { return server_; }
  // Messages applied per client id (every good line counts).
  const std::map<int, size_t>& applied() const { return applied_; }
  size_t applied_total() const { return applied_total_; }
  // Commands taken from CMD lines since the last call, for the run log.
  std::vector<control::Command> take_commands();

 private:
  ControlSessionOptions options_;
  TcpServer server_;
  control::DiscreteController fsm_;
  control::Signal signal_;
  std::optional<std::string> reset_;
  std::vector<Received> received_;
  std::vector<control::Command> commands_;
  std::map<int, size_t> applied_;
  size_t applied_total_ = 0;
  double last_sen_ = -1e300;
};

}  // namespace dome::sim::net
