#pragma once
// Metrics of a run (SPEC §10, thesis section 5.2.3) from its log: time,
// collisions, mean and maximum speed, path length, mean distance from the
// centre line (area between the piecewise-cubic-Hermite path and the centre
// line over the centre line's length), I_x and R_bfhf of the left-right
// control component x = (left - right) / 2 (percent), zero-order held and
// resampled at 100 Hz, by Welch's method with a Hamming window and a 1024-point
// FFT; and maps of time spent and collisions per place.

#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim2d/run_log.h"
#include "sim2d/world.h"

namespace dome::sim {

struct MetricsOptions {
  // Limits that keep the work proportional to the run, not to a typo: the
  // map's cells, the FFT, and the rates that set how many samples a run
  // becomes (1 kHz and 1 ms are ten times finer than any log).
  static constexpr double kMaxMapCells = 4e6;
  static constexpr int kMaxFftPoints = 1 << 20;
  static constexpr double kMaxResampleHz = 1e4;
  static constexpr double kMinPathSampleS = 1e-4;

  double resample_hz = 100;  // zero-order hold rate of the control signal
  int fft_points = 1024;     // Welch segment length and FFT size
  double overlap = 0.5;      // Welch segment overlap
  double low_band_hz = 5;    // R_bfhf = P(0, low] / P(low, high]; DC excluded
  double high_band_hz = 50;
  double path_sample_s = 0.01;  // spacing of the Hermite path samples
  double map_cell_m = 0.5;      // cell size of the maps

  // Throws InputError naming the field: rates and sizes positive and within
  // the limits above, the FFT a power of two from 8 to kMaxFftPoints,
  // overlap in [0, 1), 0 < low band < high band.
  void validate() const;
};

struct Metrics {
  double time_s = 0;
  size_t collisions = 0;
  double mean_speed_m_s = 0;          // path length / time
  double max_speed_m_s = 0;           // of |v| in the log
  double path_length_m = 0;           // of the Hermite path
  double mean_centre_distance_m = 0;  // NaN without a centre line
  double ix = 0;                      // mean of x^2, percent^2
  double r_bfhf = 0;                  // NaN when the high band has no power
};

Metrics compute_metrics(const RunLogData& log, const World& world, const MetricsOptions& options = {});
nlohmann::json to_json(const Metrics& m);

// Maps per place: seconds spent, collisions, and the mean |x| of the control
// per cell (cells of options.map_cell_m over the world's bounds, row-major
// from (min.x, min.y)).
struct PlaceMaps {
  int nx = 0, ny = 0;
  double cell_m = 0;
  Vec2 origin;
  std::vector<double> time_s, collisions, mean_abs_x;
};
PlaceMaps place_maps(const RunLogData& log, const World& world, const MetricsOptions& options = {});
nlohmann::json to_json(const PlaceMaps& m);

// --- the numerical pieces, exposed for tests ---

// Piecewise cubic Hermite interpolant with Fritsch-Carlson (PCHIP) slopes:
// shape-preserving, no overshoot. t strictly increasing.
class Pchip {
 public:
  Pchip(std::vector<double> t, std::vector<double> y);
  double operator()(double t) const;

 private:
  std::vector<double> t_, y_, d_;
};

// Mean distance from the centre line: area between the path (x(t), y(t)
// sampled every `dt`) and the centre line, over the centre line's length.
double mean_centre_distance(const std::vector<double>& t, const std::vector<double>& x,
                            const std::vector<double>& y, const std::vector<Vec2>& centre_line, double dt);

// In-place radix-2 FFT; the size must be a power of two.
void fft(std::vector<std::complex<double>>* a);
// One-sided Welch PSD (power per Hz) at n/2 + 1 frequencies k fs / n, Hamming
// window, segments of n samples with the given overlap (a shorter signal is
// one zero-padded segment). Mean not removed.
std::vector<double> welch_psd(const std::vector<double>& x, double fs, int n, double overlap);
// Zero-order hold of (t, v) sampled at `hz` from t[0] to t.back().
std::vector<double> zero_order_hold(const std::vector<double>& t, const std::vector<double>& v, double hz);

}  // namespace dome::sim
