#include "sim2d/net/protocol.h"

#include <charconv>
#include <cmath>
#include <vector>

namespace dome::sim::net {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

struct Field {
  std::string_view key;
  std::string_view value;
};

// Splits "TYPE {K v} {K v}" into the type and its fields; false on a
// malformed group (reason set).
bool split_fields(std::string_view line, std::string_view* type, std::vector<Field>* fields,
                  std::string* reason) {
  size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  const size_t type_begin = i;
  while (i < line.size() && !is_space(line[i]) && line[i] != '{') ++i;
  *type = line.substr(type_begin, i - type_begin);
  if (type->empty()) {
    *reason = "empty line";
    return false;
  }
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return true;
    if (line[i] != '{') {
      *reason = "expected '{' at column " + std::to_string(i + 1);
      return false;
    }
    const size_t close = line.find('}', i);
    if (close == std::string_view::npos) {
      *reason = "unclosed '{' at column " + std::to_string(i + 1);
      return false;
    }
    std::string_view inner = line.substr(i + 1, close - i - 1);
    while (!inner.empty() && is_space(inner.front())) inner.remove_prefix(1);
    while (!inner.empty() && is_space(inner.back())) inner.remove_suffix(1);
    const size_t sp = inner.find_first_of(" \t");
    Field f;
    f.key = inner.substr(0, sp);
    if (sp != std::string_view::npos) {
      f.value = inner.substr(sp + 1);
      while (!f.value.empty() && is_space(f.value.front())) f.value.remove_prefix(1);
    }
    if (f.key.empty()) {
      *reason = "empty field at column " + std::to_string(i + 1);
      return false;
    }
    fields->push_back(f);
    i = close + 1;
  }
}

const Field* find(const std::vector<Field>& fields, std::string_view key) {
  for (const Field& f : fields) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

bool parse_unit(const Field* f, const char* key, double* out, std::string* reason) {
  if (!f) {
    *reason = std::string("missing {") + key + " ...}";
    return false;
  }
  double v = 0;
  const char* b = f->value.data();
  const char* e = b + f->value.size();
  if (!f->value.empty() && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  if (f->value.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) {
    *reason = std::string(key) + ": expected a number in [-1, 1], got '" + std::string(f->value) + "'";
    return false;
  }
  if (v < -1 || v > 1) {
    *reason = std::string(key) + ": " + std::string(f->value) + " is outside [-1, 1]";
    return false;
  }
  *out = v;
  return true;
}

}  // namespace

std::optional<ClientMessage> parse_message(std::string_view line, std::string* reason) {
  std::string_view type;
  std::vector<Field> fields;
  if (!split_fields(line, &type, &fields, reason)) return std::nullopt;
  ClientMessage m;
  if (type == "DRIVE") {
    m.kind = ClientMessage::Kind::kDrive;
    if (!parse_unit(find(fields, "Left"), "Left", &m.left, reason)) return std::nullopt;
    if (!parse_unit(find(fields, "Right"), "Right", &m.right, reason)) return std::nullopt;
    return m;
  }
  if (type == "CMD") {
    m.kind = ClientMessage::Kind::kCommand;
    const Field* f = find(fields, "Name");
    if (!f) {
      *reason = "missing {Name FORWARD|REVERSE|LEFT|RIGHT|STOP}";
      return std::nullopt;
    }
    const auto c = control::parse_command(f->value);
    if (!c || f->value.size() == 1) {  // words only on the wire
      *reason =
          "unknown command '" + std::string(f->value) + "'; expected FORWARD, REVERSE, LEFT, RIGHT or STOP";
      return std::nullopt;
    }
    m.command = *c;
    return m;
  }
  if (type == "RESET") {
    m.kind = ClientMessage::Kind::kReset;
    if (const Field* f = find(fields, "Start")) m.start = std::string(f->value);
    return m;
  }
  *reason = "unknown message '" + std::string(type.substr(0, 40)) + "'; expected DRIVE, CMD or RESET";
  return std::nullopt;
}

void append_number(std::string* out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v);  // no "-0"
  out->append(buf, r.ptr);
}

void append_group(std::string* out, const char* name, std::initializer_list<double> values) {
  *out += " {";
  *out += name;
  char separator = ' ';
  for (const double v : values) {
    *out += separator;
    append_number(out, v);
    separator = ',';
  }
  *out += '}';
}

std::string format_sen(double t, double x, double y, double yaw) {
  std::string s = "SEN";
  append_group(&s, "Time", {t});
  s += " {Type GroundTruth} {Name GroundTruth}";
  append_group(&s, "Location", {x, y, 0});
  append_group(&s, "Orientation", {0, 0, yaw});
  return s + "\n";
}

std::string format_touch(double t, double x, double y, const std::string& object) {
  std::string s = "TOUCH";
  append_group(&s, "Time", {t});
  append_group(&s, "Location", {x, y});
  return s + " {Object " + object + "}\n";
}

std::string format_sta(double t, const std::string& state, double left_pct, double right_pct) {
  std::string s = "STA";
  append_group(&s, "Time", {t});
  s += " {State " + state + "}";
  append_group(&s, "Control", {left_pct, right_pct});
  return s + "\n";
}

std::string format_err(const std::string& reason) {
  std::string s = "ERR {Reason ";
  for (char c : reason) s += (c == '\n' || c == '\r' || c == '{' || c == '}') ? ' ' : c;
  s += "}\n";
  return s;
}

}  // namespace dome::sim::net
