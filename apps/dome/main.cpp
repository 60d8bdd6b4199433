// dome: the command-line front of the toolkit (SPEC §11). Exit codes: 0 done,
// 2 bad input (one line on stderr naming file, line and field), 1 anything
// else that went wrong.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include "apps/dome/commands.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace {

// The error is one line whatever the user typed: a newline or another
// control character inside a value, or bytes that are not UTF-8 in a file
// name, are shown escaped ("\n", "\xff") instead of breaking the line or the
// terminal.
void print_error_line(const std::string& text) { std::cerr << dome::printable_line(text) << "\n"; }

}  // namespace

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
    print_error_line(std::string("dome: ") + e.what() + " (see --help)");
    return 2;
  } catch (const dome::InputError& e) {
    print_error_line(e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // Every path the program touches came from the user: a path that cannot
    // be made or read is bad input, named by the path.
    print_error_line(e.path1().string() + ": " + e.code().message());
    return 2;
  } catch (const std::bad_alloc&) {
    print_error_line("dome: out of memory (a size or count given is too large for this machine)");
    return 1;
  } catch (const std::exception& e) {
    print_error_line(std::string("dome: ") + e.what());
    return 1;
  }
  return 0;
}
