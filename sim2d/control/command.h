#pragma once
// The five commands of the discrete-command controller (SPEC §10, thesis
// section 5.2.1) and their names: letters F/B/L/R/S for `dome fsm`, words
// FORWARD/REVERSE/LEFT/RIGHT/STOP for scripts, logs and the TCP protocol.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dome::sim::control {

enum class Command { kForward, kReverse, kLeft, kRight, kStop };

inline constexpr std::array<Command, 5> kAllCommands = {Command::kForward, Command::kReverse, Command::kLeft,
                                                        Command::kRight, Command::kStop};

// "FORWARD", "REVERSE", "LEFT", "RIGHT", "STOP".
const char* command_name(Command c);
// 'F', 'B', 'L', 'R', 'S' (B for back: R is taken by RIGHT).
char command_letter(Command c);

// Accepts a word (any case) or a letter; nullopt for anything else.
std::optional<Command> parse_command(std::string_view text);

// "F,F,R,LEFT" -> the commands, in order ("" -> none). Throws
// InputError("", 0, field, ...) naming the position of an unknown command.
std::vector<Command> parse_command_list(const std::string& text, const std::string& field = "commands");

}  // namespace dome::sim::control
