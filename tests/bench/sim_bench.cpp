// Headless simulation speed with logging (issue 7: at least 1000x real time).
// The log is flushed line by line (a syscall per line): every step (200 Hz)
// or at 20 Hz, the rate to use for long batch runs. Reports simulated seconds
// per CPU second as the counter "realtime_factor".
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sim2d/run_log.h"
#include "sim2d/simulation.h"

namespace {

void run(benchmark::State& state, const dome::sim::World& world, bool log_every_step) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sim_bench_" + std::to_string(::getpid()) + ".csv"))
          .string();
  const int steps = 200 * 60;  // one simulated minute at the default 200 Hz
  double sim_seconds = 0;
  for (auto _ : state) {
    dome::sim::Simulation s(world, dome::sim::thesis_chair(), world.start());
    dome::sim::RunLog log(path);
    for (int i = 0; i < steps; ++i) {
      s.set_control({70 + 30 * std::sin(i * 0.003), 70 + 30 * std::cos(i * 0.002)});
      s.step();
      if (log_every_step || i % 10 == 0) log.write(s.state(), "q0", "");
      log.write_touches(s.state(), s.touches(), "q0");
    }
    sim_seconds += s.state().t;
  }
  std::filesystem::remove(path);
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
}

void BM_SimTrackLogEveryStep(benchmark::State& state) { run(state, dome::sim::track_world(), true); }
void BM_SimTrackLog20Hz(benchmark::State& state) { run(state, dome::sim::track_world(), false); }
void BM_SimHallLogEveryStep(benchmark::State& state) { run(state, dome::sim::hall_world(), true); }

BENCHMARK(BM_SimTrackLogEveryStep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimTrackLog20Hz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimHallLogEveryStep)->Unit(benchmark::kMillisecond);

}  // namespace
