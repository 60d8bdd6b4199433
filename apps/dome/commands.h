#pragma once
// The `dome` subcommands. To add one: write cmd_<name>.cpp with a function
// add_<name>_command(CLI::App&) that creates the subcommand, maps its flags
// onto the library's options struct and sets a callback; declare it here,
// call it from main.cpp and list the file in apps/CMakeLists.txt. Callbacks
// throw dome::InputError for bad input (main prints it as one line and exits
// 2) and write files through dome::AtomicFile.

#include <CLI/CLI.hpp>

namespace dome::cli {

void add_project_command(CLI::App& app);

}  // namespace dome::cli
