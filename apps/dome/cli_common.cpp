#include "apps/dome/cli_common.h"

#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <iostream>

#include "projection/csv.h"

namespace dome::cli {

void add_json_flag(CLI::App& command, bool* json) {
  command.add_flag("--json", *json, "Print one JSON object with the results on stdout");
}

void print_summary(const nlohmann::json& summary, bool json) {
  if (json) {
    std::cout << summary.dump() << "\n";
    return;
  }
  for (const auto& [key, value] : summary.items()) {
    std::cout << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
  }
}

std::vector<Eigen::Vector2d> read_pixel_csv(const std::string& path) {
  const CsvFile csv = CsvFile::read(path);
  csv.require_header({"x_px", "y_px"});
  std::vector<Eigen::Vector2d> points;
  points.reserve(csv.records().size());
  for (const auto& r : csv.records()) points.emplace_back(csv.number(r, 0), csv.number(r, 1));
  return points;
}

void append_number(std::string* out, double value) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  out->append(buf, result.ptr);
}

Progress::Progress(std::string label, size_t total)
    : label_(std::move(label)), total_(total) {
  const char* env = std::getenv("DOME_PROGRESS");
  enabled_ = (env != nullptr && std::string(env) == "1") || ::isatty(STDERR_FILENO);
}

void Progress::update(size_t done) {
  if (!enabled_ || total_ == 0) return;
  const int percent = static_cast<int>(100 * done / total_);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::cerr << "\r" << label_ << ": " << done << "/" << total_ << " (" << percent << "%)" << std::flush;
}

void Progress::finish() {
  if (enabled_ && last_percent_ >= 0) std::cerr << "\n";
}

}  // namespace dome::cli
