#include "sim2d/run_log.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim2d/error.h"

namespace dome::sim {
namespace {

const char* kHeader = "t,x,y,heading,v,omega,left,right,state,event,castor_left,castor_right\n";

void append(std::string* out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

// Log text fields never contain commas or newlines.
std::string clean(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (c == ',' || c == '\n' || c == '\r') c = ' ';
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  size_t start = 0;
  for (;;) {
    const size_t c = line.find(',', start);
    f.push_back(line.substr(start, c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return f;
}

}  // namespace

RunLog::RunLog(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error(path + ": cannot create the run log");
  std::fputs(kHeader, file_);
  std::fflush(file_);
}

RunLog::~RunLog() {
  if (file_) std::fclose(file_);
}

void RunLog::write(const ChairState& s, const std::string& controller_state, const std::string& event) {
  line_.clear();
  const double nums[] = {s.t, s.pose.x, s.pose.y, s.pose.heading, s.v, s.omega, s.control.left_pct,
                         s.control.right_pct};
  for (double v : nums) {
    append(&line_, v);
    line_ += ',';
  }
  line_ += clean(controller_state);
  line_ += ',';
  line_ += clean(event);
  line_ += ',';
  append(&line_, s.castor_left_rad);
  line_ += ',';
  append(&line_, s.castor_right_rad);
  line_ += '\n';
  // One write per line, flushed to the kernel: a SIGKILL loses at most the
  // line being written.
  std::fwrite(line_.data(), 1, line_.size(), file_);
  std::fflush(file_);
}

void RunLog::write_touches(const ChairState& state, const std::vector<TouchEvent>& touches,
                           const std::string& controller_state) {
  for (const auto& t : touches) {
    std::string e = "touch:" + clean(t.object) + "@";
    append(&e, t.x);
    e += ';';
    append(&e, t.y);
    write(state, controller_state, e);
  }
}

RunLogData read_run_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) throw InputError(path, 0, "", "the file is empty");
  std::vector<std::string> lines;
  size_t start = 0;
  bool last_complete = true;
  while (start < text.size()) {
    const size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      lines.push_back(text.substr(start));
      last_complete = false;
      break;
    }
    std::string l = text.substr(start, nl - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
    start = nl + 1;
  }
  const auto header = split(lines[0]);
  const char* need[] = {"t", "x", "y", "heading", "v", "omega", "left", "right", "state", "event"};
  int col[10];
  for (int k = 0; k < 10; ++k) {
    col[k] = -1;
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == need[k]) col[k] = static_cast<int>(i);
    if (col[k] < 0) throw InputError(path, 1, need[k], "missing column");
  }
  RunLogData data;
  for (size_t li = 1; li < lines.size(); ++li) {
    const bool last = li + 1 == lines.size();
    const int line_no = static_cast<int>(li + 1);
    if (lines[li].empty() && last) break;
    const auto f = split(lines[li]);
    try {
      if (f.size() != header.size())
        throw InputError(path, line_no, "", "expected " + std::to_string(header.size()) + " fields, got " +
                                                std::to_string(f.size()));
      LogRecord r;
      double* nums[] = {&r.t, &r.x, &r.y, &r.heading, &r.v, &r.omega, &r.left, &r.right};
      for (int k = 0; k < 8; ++k) {
        const std::string& s = f[col[k]];
        const auto res = std::from_chars(s.data(), s.data() + s.size(), *nums[k]);
        if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(*nums[k]))
          throw InputError(path, line_no, need[k], "expected a finite number, got '" + s + "'");
      }
      if (!data.records.empty() && r.t < data.records.back().t)
        throw InputError(path, line_no, "t", "time goes backwards");
      r.state = f[col[8]];
      r.event = f[col[9]];
      if (r.event.rfind("touch:", 0) == 0) {
        TouchEvent t;
        t.t = r.t;
        const std::string body = r.event.substr(6);
        const size_t at = body.rfind('@');
        t.object = body.substr(0, at);
        t.x = r.x;
        t.y = r.y;
        if (at != std::string::npos) {
          const std::string where = body.substr(at + 1);
          const size_t semi = where.find(';');
          if (semi != std::string::npos) {
            t.x = std::strtod(where.substr(0, semi).c_str(), nullptr);
            t.y = std::strtod(where.substr(semi + 1).c_str(), nullptr);
          }
        }
        data.touches.push_back(t);
      }
      data.records.push_back(r);
    } catch (const InputError&) {
      // A last line cut short by a killed run is dropped; anything else is bad input.
      if (last && !last_complete) break;
      throw;
    }
  }
  return data;
}

}  // namespace dome::sim
