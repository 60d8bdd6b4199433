#pragma once
// The `dome` subcommands. To add one, write apps/dome/cmd_<name>.cpp defining
//   namespace dome::cli { void add_<name>_command(CLI::App& app); }
// which creates the subcommand with new_command<Args>() (cli_common.h),
// maps its flags onto the library's options struct (documenting each
// default in the flag's help and naming the field each flag sets) and sets
// the callback with Command::run. apps/CMakeLists.txt finds the file and
// registers the function; nothing else needs editing. Callbacks throw
// dome::InputError for bad input (main prints it as one line and exits 2)
// and write files through dome::AtomicFile so that nothing half-written is
// ever left.

#include <CLI/CLI.hpp>

#include "apps/dome/all_commands.inc"
