#include "projection/core/text.h"

#include <charconv>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "projection/core/error.h"

namespace dome {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

size_t check_input_file(const std::string& path, size_t max_bytes, const std::string& field) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw InputError(path, 0, field, "no such file (check the path)");
  if (std::filesystem::is_directory(status)) throw InputError(path, 0, field, "is a folder, not a file");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path, 0, field, "not a regular file (a FIFO, socket or device cannot be read as input)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, 0, field, "cannot read the file's size: " + ec.message());
  if (size > max_bytes) {
    throw InputError(path, 0, field,
                     "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(max_bytes) + " for this kind of input");
  }
  return static_cast<size_t>(size);
}

std::string read_text_file(const std::string& path, size_t max_bytes) {
  check_input_file(path, max_bytes);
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

namespace {

// Length of the valid UTF-8 sequence at text[i] (1..4), or 0 when the bytes
// there are not one (overlong forms, surrogates and code points above
// U+10FFFF included).
size_t utf8_sequence_length(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  size_t n = 0;
  uint32_t cp = 0;
  if (b >= 0xc2 && b <= 0xdf) n = 2, cp = b & 0x1f;
  else if (b >= 0xe0 && b <= 0xef) n = 3, cp = b & 0x0f;
  else if (b >= 0xf0 && b <= 0xf4) n = 4, cp = b & 0x07;
  else return 0;
  if (i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3f);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
    return 0;
  return n;
}

}  // namespace

std::string printable_line(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b >= 0x20 && b < 0x7f) {
      out += text[i++];
    } else if (b == '\n') {
      out += "\\n", ++i;
    } else if (b == '\t') {
      out += "\\t", ++i;
    } else if (const size_t n = b >= 0x80 ? utf8_sequence_length(text, i) : 0; n > 0) {
      out.append(text.substr(i, n)), i += n;
    } else {
      out += "\\x";
      out += kHex[b >> 4];
      out += kHex[b & 15];
      ++i;
    }
  }
  return out;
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
