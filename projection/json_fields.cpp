#include "projection/json_fields.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "projection/error.h"

namespace dome {
namespace {

std::string type_name(const nlohmann::json& j) { return j.type_name(); }

std::vector<double> json_numbers(const nlohmann::json& object, const char* key, size_t n,
                                 const std::string& file, const std::string& path) {
  const auto& v = json_field(object, key, file, path);
  const std::string p = json_path(path, key);
  if (!v.is_array()) throw InputError(file, 0, p, "need " + std::to_string(n) + " numbers, got " + type_name(v));
  if (v.size() != n) {
    throw InputError(file, 0, p, "need " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  }
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      throw InputError(file, 0, json_path(p, i), "need a finite number");
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path, 0, "", "the file is empty");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into a line number.
    const size_t upto = std::min<size_t>(e.byte, text.size());
    int line = 1;
    for (size_t i = 0; i + 1 < upto; ++i) line += text[i] == '\n';
    throw InputError(path, line, "", "not valid JSON");
  }
}

const nlohmann::json& json_field(const nlohmann::json& object, const char* key, const std::string& file,
                                 const std::string& path) {
  if (!object.is_object()) throw InputError(file, 0, path.empty() ? "(top level)" : path, "need a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(file, 0, json_path(path, key), "missing field");
  return *it;
}

double json_number(const nlohmann::json& object, const char* key, const std::string& file,
                   const std::string& path) {
  const auto& v = json_field(object, key, file, path);
  if (!v.is_number()) throw InputError(file, 0, json_path(path, key), "need a number, got " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, 0, json_path(path, key), "need a finite number");
  return d;
}

double json_positive(const nlohmann::json& object, const char* key, const std::string& file,
                     const std::string& path) {
  const double d = json_number(object, key, file, path);
  if (!(d > 0)) throw InputError(file, 0, json_path(path, key), "must be positive, got " + std::to_string(d));
  return d;
}

double json_non_negative(const nlohmann::json& object, const char* key, const std::string& file,
                         const std::string& path) {
  const double d = json_number(object, key, file, path);
  if (d < 0) throw InputError(file, 0, json_path(path, key), "must not be negative, got " + std::to_string(d));
  return d;
}

int json_int(const nlohmann::json& object, const char* key, const std::string& file, const std::string& path) {
  const auto& v = json_field(object, key, file, path);
  if (!v.is_number_integer()) throw InputError(file, 0, json_path(path, key), "need a whole number");
  return v.get<int>();
}

std::string json_string(const nlohmann::json& object, const char* key, const std::string& file,
                        const std::string& path) {
  const auto& v = json_field(object, key, file, path);
  if (!v.is_string()) throw InputError(file, 0, json_path(path, key), "need a string, got " + type_name(v));
  return v.get<std::string>();
}

Eigen::Vector3d json_vector3(const nlohmann::json& object, const char* key, const std::string& file,
                             const std::string& path) {
  const auto v = json_numbers(object, key, 3, file, path);
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d json_vector2(const nlohmann::json& object, const char* key, const std::string& file,
                             const std::string& path) {
  const auto v = json_numbers(object, key, 2, file, path);
  return {v[0], v[1]};
}

}  // namespace dome
