#include "sim2d/error.h"

namespace dome::sim {
namespace {

std::string format(const std::string& file, int line, const std::string& field, const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!field.empty()) s += s.empty() ? field : ": " + field;
  return s.empty() ? message : s + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(format(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(std::move(message)) {}

}  // namespace dome::sim
