#pragma once
// Bad input to sim2d (a world, a chair, a log). sim2d stands alone, so it has
// its own error type with the same shape as dome::InputError; apps/ converts
// it (see to_dome_error in the subcommands) and exits 2. what() reads
// "track.json:12: walls[3].points: the wall crosses itself at segment 4".

#include <stdexcept>
#include <string>

namespace dome::sim {

class InputError : public std::runtime_error {
 public:
  // line 0: the input has no line for this error (a command-line value).
  InputError(std::string file, int line, std::string field, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

}  // namespace dome::sim
