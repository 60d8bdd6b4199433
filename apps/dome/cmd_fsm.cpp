// dome fsm: run the five-command controller on a list of commands (SPEC §10,
// §11) and show every step: the command, whether layer 1 accepted it, the
// state, the machine's own signal and the output after layer 2.

#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "projection/error.h"
#include "sim2d/control/discrete_controller.h"

namespace dome::cli {
namespace {

struct FsmArgs {
  std::string commands;
  bool json = false;
};

std::vector<sim::control::Command> parse_letters(const std::string& text) {
  std::vector<sim::control::Command> out;
  if (text.empty()) return out;
  std::stringstream in(text);
  std::string item;
  int position = 0;
  while (std::getline(in, item, ',')) {
    ++position;
    const auto c = sim::control::parse_command(item);
    if (!c) {
      throw InputError("", 0, "--commands",
                       "unknown command '" + item + "' at position " + std::to_string(position) +
                           "; expected letters F, B, L, R, S (or FORWARD, REVERSE, LEFT, RIGHT, STOP)");
    }
    out.push_back(*c);
  }
  if (text.back() == ',') throw InputError("", 0, "--commands", "empty command after the last comma");
  return out;
}

void run_fsm(const FsmArgs& a) {
  const auto commands = parse_letters(a.commands);
  sim::control::DiscreteController fsm;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto c : commands) {
    const bool accepted = fsm.apply(c);
    const auto out = fsm.output();
    steps.push_back({{"command", std::string(1, sim::control::command_letter(c))},
                     {"accepted", accepted},
                     {"state", sim::control::state_name(fsm.state())},
                     {"internal", {fsm.internal().left, fsm.internal().right}},
                     {"output", {out.left, out.right}}});
  }
  if (a.json) {
    std::cout << nlohmann::json{{"steps", steps}}.dump() << "\n";
    return;
  }
  std::cout << "step command accepted state internal(L,R) output(L,R)\n";
  for (size_t i = 0; i < steps.size(); ++i) {
    const auto& s = steps[i];
    std::cout << i + 1 << " " << s["command"].get<std::string>() << " " << (s["accepted"].get<bool>() ? "yes" : "no")
              << " " << s["state"].get<std::string>() << " " << s["internal"][0] << "," << s["internal"][1] << " "
              << s["output"][0] << "," << s["output"][1] << "\n";
  }
}

}  // namespace

void add_fsm_command(CLI::App& app) {
  auto args = std::make_shared<FsmArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fsm",
      "Run the five-command controller (thesis section 5.2.1, SPEC §10) from standstill on a list of commands "
      "and print each step: state (q0 straight, q1 left, q2 right), the machine's signal and the output");
  cmd->add_option("--commands", args->commands,
                  "Comma-separated letters F (forward), B (reverse), L (left), R (right), S (stop), e.g. F,F,R")
      ->required();
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] { run_fsm(*args); });
}

}  // namespace dome::cli
