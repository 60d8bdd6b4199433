#pragma once
// Reading typed fields out of JSON documents with errors that name the path
// of the field ("setups[1].lens_m"), so every loader reports bad input the
// same way.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace dome {

// Parses a JSON file; throws InputError naming the file (and the line of a
// syntax error).
nlohmann::json read_json_file(const std::string& path);

// Field accessors. `path` is the field's full name for messages; `file` the
// document it came from. All throw InputError for a missing field, the wrong
// type, or a non-finite number.
const nlohmann::json& json_field(const nlohmann::json& object, const char* key, const std::string& file,
                                 const std::string& path);
double json_number(const nlohmann::json& object, const char* key, const std::string& file,
                   const std::string& path);
double json_positive(const nlohmann::json& object, const char* key, const std::string& file,
                     const std::string& path);
double json_non_negative(const nlohmann::json& object, const char* key, const std::string& file,
                         const std::string& path);
int json_int(const nlohmann::json& object, const char* key, const std::string& file, const std::string& path);
std::string json_string(const nlohmann::json& object, const char* key, const std::string& file,
                        const std::string& path);
Eigen::Vector3d json_vector3(const nlohmann::json& object, const char* key, const std::string& file,
                             const std::string& path);
Eigen::Vector2d json_vector2(const nlohmann::json& object, const char* key, const std::string& file,
                             const std::string& path);

// "setups" + 1 -> "setups[1]", "frame" + "width" -> "frame.width".
inline std::string json_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
inline std::string json_path(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

}  // namespace dome
