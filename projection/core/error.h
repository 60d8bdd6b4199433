#pragma once
// Errors the libraries report to their callers. Libraries never print or
// exit: they throw these, and apps/ turns them into one line and exit code 2.

#include <stdexcept>
#include <string>

namespace dome {

// Bad input: a file, a line (0 when the input has no lines, e.g. JSON), a
// field, and what is wrong with it. what() reads
// "survey.json:setups[1].lens_m: need 3 numbers, got 2" or
// "points.csv:12: y_px: not a number: 'abc'".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

  // The same error, attributed to a file (for errors raised while parsing a
  // document that did not know its own name).
  InputError in_file(const std::string& file) const;

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

// Runs `f` and returns what it returns; an InputError it throws that names
// no file (an options struct's validate(), say) is attributed to `file`.
template <class F>
auto with_file(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw e.in_file(file);
  }
}

}  // namespace dome
