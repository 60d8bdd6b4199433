#include "sim2d/control/command.h"

#include <cctype>

#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome::sim::control {

const char* command_name(Command c) {
  switch (c) {
    case Command::kForward: return "FORWARD";
    case Command::kReverse: return "REVERSE";
    case Command::kLeft: return "LEFT";
    case Command::kRight: return "RIGHT";
    case Command::kStop: return "STOP";
  }
  return "?";
}

char command_letter(Command c) {
  switch (c) {
    case Command::kForward: return 'F';
    case Command::kReverse: return 'B';
    case Command::kLeft: return 'L';
    case Command::kRight: return 'R';
    case Command::kStop: return 'S';
  }
  return '?';
}

std::optional<Command> parse_command(std::string_view text) {
  std::string upper;
  for (char ch : text) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (Command c : kAllCommands) {
    if (upper == command_name(c) || (upper.size() == 1 && upper[0] == command_letter(c))) return c;
  }
  if (upper == "FWD" || upper == "REV") return upper == "FWD" ? Command::kForward : Command::kReverse;  // Fig. 5.2
  return std::nullopt;
}

std::vector<Command> parse_command_list(const std::string& text, const std::string& field) {
  std::vector<Command> out;
  if (text.empty()) return out;
  const std::vector<std::string> items = split_list(text);
  for (size_t i = 0; i < items.size(); ++i) {
    const auto c = parse_command(items[i]);
    if (!c) {
      throw InputError("", 0, field,
                       "unknown command '" + items[i] + "' at position " + std::to_string(i + 1) +
                           "; expected letters F, B, L, R, S (or FORWARD, REVERSE, LEFT, RIGHT, STOP) separated by "
                           "commas");
    }
    out.push_back(*c);
  }
  return out;
}

}  // namespace dome::sim::control
