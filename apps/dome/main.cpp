// dome: the command-line front of the toolkit (SPEC §11). Exit codes: 0 done,
// 2 bad input (one line on stderr naming file, line and field), 1 anything
// else that went wrong.

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/dome/commands.h"
#include "projection/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"dome: geometry, calibration and simulation for single-projector dome displays"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  dome::cli::add_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dome: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const dome::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dome: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
