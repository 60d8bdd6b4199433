#pragma once
// Helpers shared by the subcommands: JSON on stdout, progress on stderr, CSV
// output, and the checks every subcommand makes on its file arguments.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dome::cli {

// Adds the --json flag every subcommand has.
void add_json_flag(CLI::App& command, bool* json);

// Prints `summary` as one JSON object on stdout (with --json), or as
// "key: value" lines for a person otherwise.
void print_summary(const nlohmann::json& summary, bool json);

// Reads a CSV whose header must be exactly `x_px,y_px` (SPEC §11) and
// returns the points; throws InputError naming file, line and column.
std::vector<Eigen::Vector2d> read_pixel_csv(const std::string& path);

// Appends a double in shortest round-trip form (fast: used for millions of
// values).
void append_number(std::string* out, double value);

// A progress line on stderr, overwritten in place ("\r"), only when stderr is
// a terminal or DOME_PROGRESS=1; finish() ends the line.
class Progress {
 public:
  Progress(std::string label, size_t total);
  void update(size_t done);
  void finish();

 private:
  std::string label_;
  size_t total_;
  bool enabled_;
  int last_percent_ = -1;
};

}  // namespace dome::cli
