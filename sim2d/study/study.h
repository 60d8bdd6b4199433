#pragma once
// The BCI study (issue 8; thesis section 5.4.1 calls for it): drive the
// track with the discrete autopilot through a simulated BCI channel for
// every cell of a grid of error rate x delay x top speed, several runs per
// cell, all cores at once (std::thread), and report completion, time,
// collisions and mean distance from the centre line per run.
// Deterministic: run k of every cell uses seed (seed + k), for the BCI
// channel and for the simulation, so cells differ only in their settings and
// the result does not depend on the number of threads.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim2d/study/track_drive.h"

namespace dome::sim::study {

struct StudyGrid {
  // The defaults span the usable region (docs/CONTROL.md): error-free, every
  // delay completes; completion falls with the error rate, and faster the
  // longer the delay; beyond about 1.5 s even error-free runs stall at the doors.
  std::vector<double> error_rates = {0, 0.1, 0.2, 0.3};  // in [0, 1]
  std::vector<double> delays_s = {0, 0.25, 0.5, 1};      // >= 0
  std::vector<double> speed_scales = {0.5};              // top speed, fraction of 6 km/h, in (0, 1]
  int runs_per_cell = 4;
  double min_interval_s = 1.0;  // between BCI commands
  uint64_t seed = 1;

  // Each run drives the track for minutes of simulated time (~0.3 s of CPU):
  // a grid of more runs than this is hours of work, and refused.
  static constexpr long kMaxRuns = 100000;

  // Throws InputError naming the field (error_rates[2], ...) for a value out
  // of range or an empty list, and runs_per_cell when the grid holds more
  // than kMaxRuns runs.
  void validate() const;
};

struct StudyRun {
  double error_rate = 0, delay_s = 0, speed_scale = 0;
  int run = 0;
  uint64_t seed = 0;
  DriveResult result;
};

struct StudyOptions {
  int threads = 0;              // 0: every core (std::thread::hardware_concurrency)
  std::string world = "track";  // shown in reports; the world itself is passed in
  DriveOptions drive;           // the base options; the grid sets bci and speed_scale

  // Throws InputError naming the field: threads >= 0, and the drive options.
  void validate() const;
};

// Called from worker threads, one call at a time, after each run.
using StudyProgress = std::function<void(size_t done, size_t total)>;

// Runs in grid order: speed, then delay, then error rate, then run.
std::vector<StudyRun> run_study(const World& world, const ChairParams& chair, const StudyGrid& grid,
                                const StudyOptions& options = {}, const StudyProgress& progress = {});

// Per cell: the mean over its runs.
struct StudyCell {
  double error_rate = 0, delay_s = 0, speed_scale = 0;
  int runs = 0;
  double completion = 0;   // fraction of runs completed
  double mean_time_s = 0;  // over completed runs (NaN when none)
  double mean_collisions = 0;
  double mean_centre_distance_m = 0;
  double mean_progress = 0;  // fraction of the path
};
std::vector<StudyCell> summarise(const std::vector<StudyRun>& runs);

// CSV with one line per run (header below) or per cell.
std::string runs_csv(const std::vector<StudyRun>& runs);
std::string cells_csv(const std::vector<StudyCell>& cells);

}  // namespace dome::sim::study
