#include "projection/core/error.h"

namespace dome {
namespace {

std::string format(const std::string& file, int line, const std::string& field, const std::string& message) {
  // Command-line values have no file: "--settings: ..." then.
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!field.empty()) s += s.empty() ? field : (line > 0 ? ": " : ":") + field;
  return s.empty() ? message : s + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(format(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(std::move(message)) {}

InputError InputError::in_file(const std::string& file) const {
  return InputError(file, line_, field_, message_);
}

}  // namespace dome
