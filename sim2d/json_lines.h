#pragma once
// Line numbers for JSON fields, so that errors in world and chair files name
// file, line and field ("track.json:14: walls[2].points: ..."). nlohmann-json
// keeps no positions, so this re-scans the text (only when there is an error).

#include <nlohmann/json.hpp>
#include <string>

namespace dome::sim {

// Line (1-based) where the value at `path` ("walls[2].points", "" = the
// document) starts in `text`; for a path that does not exist, the line of its
// nearest existing parent. 0 when `text` is empty or not JSON.
int json_line(const std::string& text, const std::string& path);

// Small typed readers that throw InputError(file, json_line(text, path), path, ...).
struct JsonReader {
  std::string file;
  std::string text;

  [[noreturn]] void fail(const std::string& path, const std::string& message) const;
  const nlohmann::json& field(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  double number(const nlohmann::json& value, const std::string& path) const;
  std::string string(const nlohmann::json& value, const std::string& path) const;
  // A [x, y] pair.
  struct XY {
    double x, y;
  };
  XY point(const nlohmann::json& value, const std::string& path) const;
};

inline std::string json_child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
inline std::string json_child(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// Reads a whole file; throws InputError(path, 0, "", "cannot open the file").
std::string read_text_file(const std::string& path);
// Parses JSON text; a syntax error throws InputError naming the line.
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

}  // namespace dome::sim
