// dome metrics: the metrics of a run log (SPEC §10, §11; thesis 5.2.3) and
// optionally the maps of time spent and collisions per place.

#include <memory>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "projection/atomic_file.h"
#include "projection/error.h"
#include "sim2d/error.h"
#include "sim2d/metrics.h"
#include "sim2d/run_log.h"
#include "sim2d/world.h"

namespace dome::cli {
namespace {

struct MetricsArgs {
  std::string log;
  std::string world;
  std::string maps;
  sim::MetricsOptions options;
  bool json = false;
};

void run_metrics(const MetricsArgs& a) {
  const sim::World world = sim::load_world(a.world);
  const sim::RunLogData log = sim::read_run_log(a.log);
  const sim::Metrics m = sim::compute_metrics(log, world, a.options);
  nlohmann::json summary = sim::to_json(m);
  summary["records"] = log.records.size();
  summary["world"] = world.name;
  summary["centre_line_m"] = world.centre_line_length();
  if (!a.maps.empty()) {
    nlohmann::json maps = sim::to_json(sim::place_maps(log, world, a.options));
    maps["world"] = sim::to_json(world);
    maps["metrics"] = sim::to_json(m);
    write_file_atomic(a.maps, maps.dump() + "\n");
    summary["maps"] = a.maps;
  }
  print_summary(summary, a.json);
}

}  // namespace

void add_metrics_command(CLI::App& app) {
  auto args = std::make_shared<MetricsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "metrics",
      "Metrics of a run log: time, collisions, mean and maximum speed, path length, mean distance from the "
      "centre line, I_x and R_bfhf of the left-right control (SPEC §10)");
  cmd->add_option("--log", args->log, "Run log CSV (t,x,y,heading,v,omega,left,right,state,event,...)")->required();
  cmd->add_option("--world", args->world, "World: hall, track, corridor or a .json file")->required();
  cmd->add_option("--maps", args->maps,
                  "Write the maps of time spent, collisions and |x| per place as JSON (for apps/scripts/plot_sim.py)");
  cmd->add_option("--cell", args->options.map_cell_m, "Map cell size, m")->capture_default_str();
  cmd->add_option("--resample-hz", args->options.resample_hz, "Zero-order hold rate of the control, Hz")
      ->capture_default_str();
  cmd->add_option("--fft", args->options.fft_points, "Welch segment length and FFT size (power of two)")
      ->capture_default_str();
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] {
    const int n = args->options.fft_points;
    if (n < 8 || (n & (n - 1)) != 0) throw InputError("", 0, "--fft", "must be a power of two, at least 8");
    if (!(args->options.map_cell_m > 0)) throw InputError("", 0, "--cell", "must be positive");
    if (!(args->options.resample_hz > 0)) throw InputError("", 0, "--resample-hz", "must be positive");
    try {
      run_metrics(*args);
    } catch (const sim::InputError& e) {
      throw InputError(e.file(), e.line(), e.field(), e.message());
    }
  });
}

}  // namespace dome::cli
