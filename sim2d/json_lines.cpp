#include "sim2d/json_lines.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "sim2d/error.h"

namespace dome::sim {
namespace {

// A minimal JSON scanner recording the starting line of every value by path.
class Scanner {
 public:
  explicit Scanner(const std::string& text) : s_(text) {}

  bool scan(std::map<std::string, int>* lines) {
    lines_ = lines;
    try {
      value("");
    } catch (const std::exception&) {
      return false;
    }
    return true;
  }

 private:
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      if (s_[i_] == '\n') ++line_;
      ++i_;
    }
  }
  char peek() {
    skip();
    if (i_ >= s_.size()) throw std::runtime_error("eof");
    return s_[i_];
  }
  std::string str() {
    std::string out;
    ++i_;  // opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      if (i_ < s_.size()) out += s_[i_++];
    }
    ++i_;
    return out;
  }
  void value(const std::string& path) {
    const char c = peek();
    (*lines_)[path] = line_;
    if (c == '{') {
      ++i_;
      if (peek() == '}') {
        ++i_;
        return;
      }
      for (;;) {
        if (peek() != '"') throw std::runtime_error("key");
        const std::string key = str();
        if (peek() != ':') throw std::runtime_error(":");
        ++i_;
        value(json_child(path, key));
        const char d = peek();
        ++i_;
        if (d == '}') return;
        if (d != ',') throw std::runtime_error(",");
      }
    } else if (c == '[') {
      ++i_;
      if (peek() == ']') {
        ++i_;
        return;
      }
      for (size_t k = 0;; ++k) {
        value(json_child(path, k));
        const char d = peek();
        ++i_;
        if (d == ']') return;
        if (d != ',') throw std::runtime_error(",");
      }
    } else if (c == '"') {
      str();
    } else {
      while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '}' && s_[i_] != ']' && s_[i_] != '\n') ++i_;
    }
  }

  const std::string& s_;
  size_t i_ = 0;
  int line_ = 1;
  std::map<std::string, int>* lines_ = nullptr;
};

}  // namespace

int json_line(const std::string& text, const std::string& path) {
  if (text.empty()) return 0;
  std::map<std::string, int> lines;
  if (!Scanner(text).scan(&lines)) return 0;
  std::string p = path;
  for (;;) {
    const auto it = lines.find(p);
    if (it != lines.end()) return it->second;
    if (p.empty()) return 0;
    const size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? "" : p.substr(0, cut);
  }
}

void JsonReader::fail(const std::string& path, const std::string& message) const {
  int line = json_line(text, path);
  if (line == 0 && !text.empty()) line = 1;
  throw InputError(file, line, path, message);
}

const nlohmann::json& JsonReader::field(const nlohmann::json& object, const std::string& key,
                                        const std::string& path) const {
  if (!object.is_object()) fail(path, "expected an object");
  const auto it = object.find(key);
  if (it == object.end()) fail(json_child(path, key), "missing field");
  return *it;
}

double JsonReader::number(const nlohmann::json& value, const std::string& path) const {
  if (!value.is_number()) fail(path, "expected a number, got " + value.dump());
  const double v = value.get<double>();
  if (!std::isfinite(v)) fail(path, "expected a finite number");
  return v;
}

std::string JsonReader::string(const nlohmann::json& value, const std::string& path) const {
  if (!value.is_string()) fail(path, "expected a string, got " + value.dump());
  return value.get<std::string>();
}

JsonReader::XY JsonReader::point(const nlohmann::json& value, const std::string& path) const {
  if (!value.is_array() || value.size() != 2) fail(path, "expected [x, y], got " + value.dump());
  return {number(value[0], json_child(path, 0)), number(value[1], json_child(path, 1))};
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file, 0, "", "the file is empty");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Byte offset -> line.
    const size_t at = std::min<size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    throw InputError(file, line, "", "not valid JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace dome::sim
