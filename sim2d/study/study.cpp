#include "sim2d/study/study.h"

#include <atomic>
#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "projection/core/csv.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome::sim::study {
namespace {

void check_list(const std::vector<double>& v, const std::string& name, double lo, double hi, bool lo_open,
                const std::string& range) {
  if (v.empty()) throw InputError("", 0, name, "needs at least one value");
  for (size_t i = 0; i < v.size(); ++i) {
    const bool low_ok = lo_open ? v[i] > lo : v[i] >= lo;
    if (!std::isfinite(v[i]) || !low_ok || v[i] > hi) {
      throw InputError("", 0, name + "[" + std::to_string(i) + "]",
                       "must be in " + range + ", got " + std::to_string(v[i]));
    }
  }
}

}  // namespace

void StudyGrid::validate() const {
  const StudyGrid& g = *this;
  check_list(g.error_rates, "error_rates", 0, 1, false, "[0, 1]");
  check_list(g.delays_s, "delays_s", 0, 3600, false, "[0, 3600] s");
  check_list(g.speed_scales, "speed_scales", 0, 1, true, "(0, 1]");
  if (g.runs_per_cell < 1) throw InputError("", 0, "runs_per_cell", "must be at least 1");
  const double runs = static_cast<double>(g.error_rates.size()) * static_cast<double>(g.delays_s.size()) *
                      static_cast<double>(g.speed_scales.size()) * g.runs_per_cell;
  if (runs > kMaxRuns) {
    throw InputError("", 0, "runs_per_cell",
                     "the grid holds " + number_text(runs) + " runs, more than " + std::to_string(kMaxRuns) +
                         "; use fewer runs per cell or fewer cells");
  }
  if (!(g.min_interval_s >= 0) || !std::isfinite(g.min_interval_s)) {
    throw InputError("", 0, "min_interval_s", "must be a finite number >= 0");
  }
}

void StudyOptions::validate() const {
  if (threads < 0) throw InputError("", 0, "threads", "must be >= 0 (0: every core)");
  drive.validate();
}

std::vector<StudyRun> run_study(const World& world, const ChairParams& chair, const StudyGrid& grid,
                                const StudyOptions& options, const StudyProgress& progress) {
  grid.validate();
  options.validate();
  std::vector<StudyRun> runs;
  for (double speed : grid.speed_scales) {
    for (double delay : grid.delays_s) {
      for (double error : grid.error_rates) {
        for (int k = 0; k < grid.runs_per_cell; ++k) {
          StudyRun r;
          r.error_rate = error;
          r.delay_s = delay;
          r.speed_scale = speed;
          r.run = k;
          r.seed = grid.seed + static_cast<uint64_t>(k);
          runs.push_back(r);
        }
      }
    }
  }
  // Shared, read-only: the path, the centre line and the clearance map.
  const control::Path path = control::plan_path(world);
  const control::Path centre(world.centre_line);
  const control::ClearanceMap room(world);

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads =
      std::min(runs.size(), static_cast<size_t>(options.threads > 0 ? options.threads : cores));
  std::atomic<size_t> next{0};
  std::mutex mutex;
  size_t done = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t i = next++; i < runs.size(); i = next++) {
      try {
        DriveOptions o = options.drive;
        o.discrete = true;
        o.autopilot.speed_scale = runs[i].speed_scale;
        o.bci.error_rate = runs[i].error_rate;
        o.bci.delay_s = runs[i].delay_s;
        o.bci.min_interval_s = grid.min_interval_s;
        o.bci.seed = runs[i].seed;
        o.sim.seed = runs[i].seed;
        runs[i].result = drive_path(world, path, centre, room, chair, o);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(done, runs.size());
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return runs;
}

std::vector<StudyCell> summarise(const std::vector<StudyRun>& runs) {
  std::vector<StudyCell> cells;
  std::map<std::tuple<double, double, double>, size_t> index;
  std::vector<int> completed;
  for (const StudyRun& r : runs) {
    const auto key = std::make_tuple(r.speed_scale, r.delay_s, r.error_rate);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, cells.size()).first;
      StudyCell c;
      c.error_rate = r.error_rate;
      c.delay_s = r.delay_s;
      c.speed_scale = r.speed_scale;
      cells.push_back(c);
      completed.push_back(0);
    }
    StudyCell& c = cells[it->second];
    ++c.runs;
    if (r.result.completed) {
      ++completed[it->second];
      c.mean_time_s += r.result.time_s;
    }
    c.mean_collisions += static_cast<double>(r.result.collisions);
    c.mean_centre_distance_m += r.result.mean_centre_distance_m;
    c.mean_progress += r.result.path_length_m > 0 ? r.result.progress_m / r.result.path_length_m : 0;
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    StudyCell& c = cells[i];
    c.completion = static_cast<double>(completed[i]) / c.runs;
    c.mean_time_s = completed[i] > 0 ? c.mean_time_s / completed[i] : std::nan("");
    c.mean_collisions /= c.runs;
    c.mean_centre_distance_m /= c.runs;
    c.mean_progress /= c.runs;
  }
  return cells;
}

std::string runs_csv(const std::vector<StudyRun>& runs) {
  CsvWriter csv(
      "error_rate,delay_s,speed_scale,run,seed,completed,time_s,collisions,mean_centre_distance_m,progress_m,"
      "path_length_m,distance_m,commands,corrupted");
  for (const StudyRun& r : runs) {
    const DriveResult& d = r.result;
    csv.number(r.error_rate).number(r.delay_s).number(r.speed_scale).integer(r.run);
    csv.integer(static_cast<long long>(r.seed)).integer(d.completed ? 1 : 0).number(d.time_s);
    csv.integer(static_cast<long long>(d.collisions)).number(d.mean_centre_distance_m).number(d.progress_m);
    csv.number(d.path_length_m).number(d.distance_m);
    csv.integer(static_cast<long long>(d.commands)).integer(static_cast<long long>(d.corrupted)).end_row();
  }
  return csv.str();
}

std::string cells_csv(const std::vector<StudyCell>& cells) {
  CsvWriter csv(
      "error_rate,delay_s,speed_scale,runs,completion,mean_time_s,mean_collisions,mean_centre_distance_m,"
      "mean_progress");
  for (const StudyCell& c : cells) {
    csv.number(c.error_rate).number(c.delay_s).number(c.speed_scale).integer(c.runs).number(c.completion);
    csv.number(c.mean_time_s)
        .number(c.mean_collisions)
        .number(c.mean_centre_distance_m)
        .number(c.mean_progress);
    csv.end_row();
  }
  return csv.str();
}

}  // namespace dome::sim::study
