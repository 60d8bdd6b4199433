#include "sim2d/control/script.h"

#include "projection/core/csv.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome::sim::control {

Script Script::parse(const std::string& text, const std::string& name) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(name, 0, "", "the script is empty; expected a header t,left,right or t,command");
  }
  const CsvFile csv = CsvFile::parse(text, name);
  const std::vector<std::string>& header = csv.header();
  Script script;
  size_t ci = 0, li = 0, ri = 0;
  if (header == std::vector<std::string>{"t", "command"}) {
    script.kind = Kind::kCommands;
    ci = 1;
  } else if (header == std::vector<std::string>{"t", "left", "right"}) {
    script.kind = Kind::kSignal;
    li = 1;
    ri = 2;
  } else if (csv.has_column("t") && csv.has_column("left") && csv.has_column("right") && header.size() > 3) {
    script.kind = Kind::kReplay;  // a run log
    li = csv.column("left");
    ri = csv.column("right");
  } else {
    throw InputError(name, csv.header_line(), "header",
                     "expected t,left,right (signal in %) or t,command, or a run log with t,left,right");
  }
  const size_t t_col = csv.has_column("t") ? csv.column("t") : 0;

  double last_t = 0;
  for (const CsvRecord& record : csv.records()) {
    ScriptRow row;
    row.line = record.line;
    row.t = csv.number(record, t_col);
    const std::string t_text = csv.text(record, t_col);
    if (row.t < 0) throw InputError(name, record.line, "t", "time must not be negative, got " + t_text);
    if (!script.rows.empty() && row.t < last_t) {
      throw InputError(name, record.line, "t",
                       "time goes backwards (" + t_text + " after " + std::to_string(last_t) + ")");
    }
    last_t = row.t;
    if (script.kind == Kind::kCommands) {
      const std::string command = csv.text(record, ci);
      row.command = parse_command(command);
      if (!row.command) {
        throw InputError(name, record.line, "command",
                         "unknown command '" + command +
                             "'; expected FORWARD, REVERSE, LEFT, RIGHT, STOP or F, B, L, R, S");
      }
    } else {
      row.signal.left = csv.number(record, li);
      row.signal.right = csv.number(record, ri);
      for (double v : {row.signal.left, row.signal.right}) {
        if (v < -100 || v > 100) {
          throw InputError(name, record.line, v == row.signal.left ? "left" : "right",
                           "control signal must be in [-100, 100] percent of top speed");
        }
      }
    }
    script.rows.push_back(row);
  }
  return script;
}

Script Script::read(const std::string& path) { return parse(read_text_file(path), path); }

ScriptedController::ScriptedController(Script script, const FsmLimits& limits)
    : script_(std::move(script)), fsm_(limits) {}

Signal ScriptedController::update(double t, std::vector<Command>* issued) {
  while (next_ < script_.rows.size() && script_.rows[next_].t <= t) {
    const ScriptRow& row = script_.rows[next_++];
    if (row.command) {
      fsm_.apply(*row.command);
      if (issued) issued->push_back(*row.command);
      signal_ = fsm_.output();
    } else {
      signal_ = row.signal;
    }
  }
  return signal_;
}

void ScriptedController::reset() {
  fsm_.reset();
  next_ = 0;
  signal_ = {};
}

}  // namespace dome::sim::control
