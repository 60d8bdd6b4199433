#pragma once
// Run logs (SPEC §10, §11): one CSV line per call, flushed at once, so a run
// killed at any moment keeps everything but perhaps its last line. Columns:
//   t,x,y,heading,v,omega,left,right,state,event,castor_left,castor_right
// (seconds, metres, radians, m/s, rad/s, percent; `state` the controller's
// state or empty; `event` empty, "cmd:NAME" or "touch:OBJECT@x;y").
// Numbers are written in shortest round-trip form: identical runs give
// identical files.

#include <cstdio>
#include <string>
#include <vector>

#include "sim2d/simulation.h"

namespace dome::sim {

class RunLog {
 public:
  // Creates (truncates) `path` and writes the header. Throws InputError
  // (the path, field "log") when it cannot, and from write() when a line
  // cannot be written whole (a full disk).
  explicit RunLog(const std::string& path);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  // One line, flushed to the operating system before returning.
  void write(const ChairState& state, const std::string& controller_state = "",
             const std::string& event = "");
  // One line per touch of the last step (event "touch:OBJECT@x;y").
  void write_touches(const ChairState& state, const std::vector<TouchEvent>& touches,
                     const std::string& controller_state = "");
  const std::string& path() const { return path_; }

 private:
  void put(const char* data, size_t size);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::string line_;  // reused buffer
};

// One parsed line of a run log.
struct LogRecord {
  double t = 0, x = 0, y = 0, heading = 0, v = 0, omega = 0, left = 0, right = 0;
  std::string state, event;
};

struct RunLogData {
  std::vector<LogRecord> records;
  // Touches parsed from "touch:" events.
  std::vector<TouchEvent> touches;
};

// Reads a run log; the columns t,x,y,heading,v,omega,left,right,state,event
// must be present (others are ignored). A last line cut short (a killed run)
// is dropped; any other bad line throws InputError(file, line, column).
RunLogData read_run_log(const std::string& path);

}  // namespace dome::sim
