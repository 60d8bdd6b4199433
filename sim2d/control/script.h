#pragma once
// Scripted control for repeatable runs (SPEC §11 `dome sim --script`): a CSV
// with header `t,left,right` (control signal in percent, held until the next
// row) or `t,command` (FORWARD/REVERSE/LEFT/RIGHT/STOP or F/B/L/R/S, fed to the
// discrete controller at time t). A run log (it has t, left and right among
// other columns) replays the logged control signal.
// Rules: times finite, >= 0 and never going backwards; blank lines and lines
// starting with '#' are skipped; CRLF accepted.

#include <optional>
#include <string>
#include <vector>

#include "sim2d/control/command.h"
#include "sim2d/control/discrete_controller.h"
#include "sim2d/control/signal.h"

namespace dome::sim::control {

struct ScriptRow {
  int line = 0;  // in the file, for messages
  double t = 0;
  std::optional<Command> command;  // set in a command script
  Signal signal;                   // used in a signal script
};

struct Script {
  enum class Kind { kSignal, kCommands, kReplay };
  Kind kind = Kind::kSignal;
  std::vector<ScriptRow> rows;

  // Throws InputError naming `name`, the line and the column.
  static Script parse(const std::string& text, const std::string& name);
  static Script read(const std::string& path);
  // Time of the last row (0 for an empty script).
  double end_time() const { return rows.empty() ? 0 : rows.back().t; }
};

// Plays a script against time. Signal scripts hold each row's signal from its
// time on ((0, 0) before the first row); command scripts drive a
// DiscreteController whose output is the signal.
class ScriptedController {
 public:
  explicit ScriptedController(Script script, const FsmLimits& limits = {});

  // Advances to time t (non-decreasing between calls) and returns the signal.
  // Commands that fell due are appended to `issued` when given.
  Signal update(double t, std::vector<Command>* issued = nullptr);

  const Script& script() const { return script_; }
  // The discrete controller (meaningful for command scripts).
  const DiscreteController& fsm() const { return fsm_; }
  void reset();

 private:
  Script script_;
  DiscreteController fsm_;
  size_t next_ = 0;
  Signal signal_;
};

}  // namespace dome::sim::control
