#include "projection/core/text.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "projection/core/error.h"

namespace dome {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file for reading (check the path)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "read error");
  return ss.str();
}

bool parse_finite_double(std::string_view text, double* value) {
  text = trim(text);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(*value);
}

void append_number(std::string* out, double value) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  out->append(buf, result.ptr);
}

std::string number_text(double value) {
  std::string s;
  append_number(&s, value);
  return s;
}

std::vector<std::string> split_list(std::string_view text, char separator) {
  std::vector<std::string> items;
  size_t start = 0;
  for (;;) {
    const size_t at = text.find(separator, start);
    items.emplace_back(
        trim(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
    if (at == std::string_view::npos) return items;
    start = at + 1;
  }
}

std::vector<double> parse_number_list(const std::string& text, const std::string& field, int count,
                                      const std::string& what, char separator) {
  const std::string expected =
      !what.empty() ? what
                    : (count >= 0 ? std::to_string(count) + " numbers" : std::string("numbers")) +
                          " separated by '" + std::string(1, separator) + "'";
  std::vector<double> values;
  for (const std::string& item : split_list(text, separator)) {
    double v = 0;
    if (!parse_finite_double(item, &v))
      throw InputError("", 0, field, "expected " + expected + ", got '" + text + "'");
    values.push_back(v);
  }
  if (count >= 0 && static_cast<int>(values.size()) != count) {
    throw InputError("", 0, field, "expected " + expected + ", got '" + text + "'");
  }
  return values;
}

}  // namespace dome
