#include "sim2d/control/command.h"

#include <cctype>

#include "projection/core/error.h"
#include "projection/core/names.h"
#include "projection/core/text.h"

namespace dome::sim::control {

namespace {
constexpr EnumNames<Command, 5> kNames = {{{Command::kForward, "FORWARD"},
                                           {Command::kReverse, "REVERSE"},
                                           {Command::kLeft, "LEFT"},
                                           {Command::kRight, "RIGHT"},
                                           {Command::kStop, "STOP"}}};
// B for back: R is taken by RIGHT.
constexpr EnumNames<Command, 5> kLetters = {{{Command::kForward, "F"},
                                             {Command::kReverse, "B"},
                                             {Command::kLeft, "L"},
                                             {Command::kRight, "R"},
                                             {Command::kStop, "S"}}};
}  // namespace

const char* command_name(Command c) { return name_of(kNames, c); }

char command_letter(Command c) { return name_of(kLetters, c)[0]; }

std::optional<Command> parse_command(std::string_view text) {
  std::string upper;
  for (char ch : text) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (Command c : kAllCommands) {
    if (upper == command_name(c) || (upper.size() == 1 && upper[0] == command_letter(c))) return c;
  }
  if (upper == "FWD" || upper == "REV")
    return upper == "FWD" ? Command::kForward : Command::kReverse;  // Fig. 5.2
  return std::nullopt;
}

std::vector<Command> parse_command_list(const std::string& text, const std::string& field) {
  std::vector<Command> out;
  if (text.empty()) return out;
  const std::vector<std::string> items = split_list(text);
  for (size_t i = 0; i < items.size(); ++i) {
    const auto c = parse_command(items[i]);
    if (!c) {
      throw InputError(
          "", 0, field,
          "unknown command '" + items[i] + "' at position " + std::to_string(i + 1) +
              "; expected letters F, B, L, R, S (or FORWARD, REVERSE, LEFT, RIGHT, STOP) separated by "
              "commas");
    }
    out.push_back(*c);
  }
  return out;
}

}  // namespace dome::sim::control
