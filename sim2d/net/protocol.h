#pragma once
// The line protocol of SPEC §10, in the style of USARSim so that clients of
// that era fit. One message per line, '\n' ends it (a '\r' before it is
// dropped); fields are `{Key value}` groups after the message type.
//
// Client -> server:
//   DRIVE {Left l} {Right r}     normalised wheel speeds in [-1, 1]
//   CMD {Name FORWARD|REVERSE|LEFT|RIGHT|STOP}
//   RESET {Start name}           `{Start}` may be left out: the default start
// Server -> client:
//   SEN {Time t} {Type GroundTruth} {Name GroundTruth} {Location x,y,0} {Orientation 0,0,yaw}
//   TOUCH {Time t} {Location x,y} {Object name}
//   STA {Time t} {State q1} {Control l,r}
//   ERR {Reason ...}             for a bad line; the connection stays open
//
// To add a message: a Kind, a case in parse_message, a format_* function,
// and a test in tests/sim2d/net_protocol_test.cpp.

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "sim2d/control/command.h"

namespace dome::sim::net {

struct ClientMessage {
  enum class Kind { kDrive, kCommand, kReset };
  Kind kind = Kind::kDrive;
  double left = 0, right = 0;                          // DRIVE, in [-1, 1]
  control::Command command = control::Command::kStop;  // CMD
  std::string start;                                   // RESET; empty: the world's default start
};

// Parses one line (without its '\n'). On failure returns nullopt and sets
// *reason to a short text for the ERR reply.
std::optional<ClientMessage> parse_message(std::string_view line, std::string* reason);

// Each returns one line ending in '\n'. Numbers in shortest round-trip form.
std::string format_sen(double t, double x, double y, double yaw);
std::string format_touch(double t, double x, double y, const std::string& object);
std::string format_sta(double t, const std::string& state, double left_pct, double right_pct);
std::string format_err(const std::string& reason);

// Appends a double in shortest round-trip form.
void append_number(std::string* out, double v);
// " {Name v1,v2,...}": one group of a message, numbers as append_number writes them.
void append_group(std::string* out, const char* name, std::initializer_list<double> values);

}  // namespace dome::sim::net
