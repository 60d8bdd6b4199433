#include "sim2d/control/script.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sim2d/control/input_error.h"

namespace dome::sim::control {
namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double number(const std::string& name, int line, const std::string& column, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || !std::isfinite(v) || errno == ERANGE) {
    throw InputError(name, line, column, "expected a finite number, got '" + text + "'");
  }
  return v;
}

int find(const std::vector<std::string>& header, const std::string& column) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == column) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

Script Script::parse(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  std::vector<std::string> header;
  int header_line = 0;
  while (header.empty() && std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    header = split(line);
    header_line = line_no;
  }
  if (header.empty()) throw InputError(name, 0, "", "the script is empty; expected a header t,left,right or t,command");

  Script script;
  const int ti = find(header, "t");
  int ci = -1, li = -1, ri = -1;
  if (header == std::vector<std::string>{"t", "command"}) {
    script.kind = Kind::kCommands;
    ci = 1;
  } else if (header == std::vector<std::string>{"t", "left", "right"}) {
    script.kind = Kind::kSignal;
    li = 1;
    ri = 2;
  } else if (ti >= 0 && find(header, "left") >= 0 && find(header, "right") >= 0 && header.size() > 3) {
    script.kind = Kind::kReplay;  // a run log
    li = find(header, "left");
    ri = find(header, "right");
  } else {
    throw InputError(name, header_line, "header",
                     "expected t,left,right (signal in %) or t,command, or a run log with t,left,right");
  }
  const size_t t_col = static_cast<size_t>(ti < 0 ? 0 : ti);

  double last_t = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw InputError(name, line_no, "", "expected " + std::to_string(header.size()) + " fields, got " +
                                              std::to_string(cells.size()));
    }
    ScriptRow row;
    row.line = line_no;
    row.t = number(name, line_no, "t", cells[t_col]);
    if (row.t < 0) throw InputError(name, line_no, "t", "time must not be negative, got " + cells[t_col]);
    if (!script.rows.empty() && row.t < last_t) {
      throw InputError(name, line_no, "t",
                       "time goes backwards (" + cells[t_col] + " after " + std::to_string(last_t) + ")");
    }
    last_t = row.t;
    if (script.kind == Kind::kCommands) {
      row.command = parse_command(cells[static_cast<size_t>(ci)]);
      if (!row.command) {
        throw InputError(name, line_no, "command",
                         "unknown command '" + cells[static_cast<size_t>(ci)] +
                             "'; expected FORWARD, REVERSE, LEFT, RIGHT, STOP or F, B, L, R, S");
      }
    } else {
      row.signal.left = number(name, line_no, "left", cells[static_cast<size_t>(li)]);
      row.signal.right = number(name, line_no, "right", cells[static_cast<size_t>(ri)]);
      for (double v : {row.signal.left, row.signal.right}) {
        if (v < -100 || v > 100) {
          throw InputError(name, line_no, v == row.signal.left ? "left" : "right",
                           "control signal must be in [-100, 100] percent of top speed");
        }
      }
    }
    script.rows.push_back(row);
  }
  return script;
}

Script Script::read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "", "cannot open the file");
  std::ostringstream s;
  s << f.rdbuf();
  return parse(s.str(), path);
}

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
