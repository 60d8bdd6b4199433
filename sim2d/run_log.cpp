#include "sim2d/run_log.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "projection/core/csv.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome::sim {
namespace {

const char* kHeader = "t,x,y,heading,v,omega,left,right,state,event,castor_left,castor_right\n";

// Log text fields never contain commas or newlines.
std::string clean(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (c == ',' || c == '\n' || c == '\r') c = ' ';
  return out;
}

// "touch:<object>@<x>;<y>": where the chair touched what (run_log.h); a
// touch without "@" is placed at the chair. A location that is not two
// finite numbers is bad input, as any other cell: strtod read "@a;b" as
// (0, 0) and "@nan;inf" as itself, and both went on into the metrics.
TouchEvent touch_of(const LogRecord& r, const std::string& path, int line) {
  TouchEvent t;
  t.t = r.t;
  const std::string body = r.event.substr(6);
  const size_t at = body.rfind('@');
  t.object = body.substr(0, at);
  t.x = r.x;
  t.y = r.y;
  if (at != std::string::npos) {
    const std::string_view where = std::string_view(body).substr(at + 1);
    const size_t semi = where.find(';');
    if (semi == std::string_view::npos || !parse_finite_double(where.substr(0, semi), &t.x) ||
        !parse_finite_double(where.substr(semi + 1), &t.y)) {
      throw InputError(path, line, "event",
                       "touch location '" + std::string(where) + "' is not x;y in metres (touch:OBJECT@x;y)");
    }
  }
  return t;
}

}  // namespace

RunLog::RunLog(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_)
    throw InputError(path, 0, "log", std::string("cannot create the run log: ") + std::strerror(errno));
  put(kHeader, std::strlen(kHeader));
}

// A full disk or a closed pipe ends the run with an error naming the log:
// a run that goes on, or reports success, with a cut log would lie.
void RunLog::put(const char* data, size_t size) {
  if (std::fwrite(data, 1, size, file_) != size || std::fflush(file_) != 0)
    throw InputError(path_, 0, "log", std::string("cannot write the run log: ") + std::strerror(errno));
}

RunLog::~RunLog() {
  if (file_) std::fclose(file_);
}

void RunLog::write(const ChairState& s, const std::string& controller_state, const std::string& event) {
  line_.clear();
  const double nums[] = {s.t, s.pose.x, s.pose.y,           s.pose.heading,
                         s.v, s.omega,  s.control.left_pct, s.control.right_pct};
  for (double v : nums) {
    append_number(&line_, v);
    line_ += ',';
  }
  line_ += clean(controller_state);
  line_ += ',';
  line_ += clean(event);
  line_ += ',';
  append_number(&line_, s.castor_left_rad);
  line_ += ',';
  append_number(&line_, s.castor_right_rad);
  line_ += '\n';
  // One write per line, flushed to the kernel: a SIGKILL loses at most the
  // line being written.
  put(line_.data(), line_.size());
}

void RunLog::write_touches(const ChairState& state, const std::vector<TouchEvent>& touches,
                           const std::string& controller_state) {
  for (const auto& t : touches) {
    std::string e = "touch:" + clean(t.object) + "@";
    append_number(&e, t.x);
    e += ';';
    append_number(&e, t.y);
    write(state, controller_state, e);
  }
}

RunLogData read_run_log(const std::string& path) {
  // A last line cut short by a killed run is dropped; anything else is bad input.
  const CsvFile csv = CsvFile::read(path, /*drop_cut_last_line=*/true);
  const char* need[] = {"t", "x", "y", "heading", "v", "omega", "left", "right", "state", "event"};
  size_t col[10];
  for (int k = 0; k < 10; ++k) col[k] = csv.column(need[k]);
  RunLogData data;
  for (const CsvRecord& rec : csv.records()) {
    LogRecord r;
    try {
      double* nums[] = {&r.t, &r.x, &r.y, &r.heading, &r.v, &r.omega, &r.left, &r.right};
      for (int k = 0; k < 8; ++k) *nums[k] = csv.number(rec, col[k]);
    } catch (const InputError&) {
      if (!rec.terminated) break;
      throw;
    }
    if (!data.records.empty() && r.t < data.records.back().t)
      throw InputError(path, rec.line, "t", "time goes backwards");
    r.state = csv.text(rec, col[8]);
    r.event = csv.text(rec, col[9]);
    if (r.event.rfind("touch:", 0) == 0) {
      try {
        data.touches.push_back(touch_of(r, path, rec.line));
      } catch (const InputError&) {
        if (!rec.terminated) break;  // a log of event-last columns, cut inside the location
        throw;
      }
    }
    data.records.push_back(r);
  }
  return data;
}

}  // namespace dome::sim
