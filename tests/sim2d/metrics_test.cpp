// Metrics on logs whose values are known in closed form (SPEC §10).
#include "sim2d/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

namespace dome::sim {
namespace {

LogRecord rec(double t, double x, double y, double v, double left, double right, std::string event = "") {
  LogRecord r;
  r.t = t;
  r.x = x;
  r.y = y;
  r.v = v;
  r.left = left;
  r.right = right;
  r.event = std::move(event);
  return r;
}

TEST(Fft, MatchesADirectDftAndClosedForms) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const size_t n = 64;
  std::vector<std::complex<double>> a(n);
  for (auto& v : a) v = {u(rng), u(rng)};
  auto b = a;
  fft(&b);
  for (size_t k = 0; k < n; ++k) {
    std::complex<double> s = 0;
    for (size_t j = 0; j < n; ++j) s += a[j] * std::polar(1.0, -2 * M_PI * double(j * k) / n);
    EXPECT_NEAR(std::abs(b[k] - s), 0, 1e-12);
  }
  // cos(2 pi 5 j / n) -> n/2 at bins 5 and n - 5.
  std::vector<std::complex<double>> c(n);
  for (size_t j = 0; j < n; ++j) c[j] = std::cos(2 * M_PI * 5 * double(j) / n);
  fft(&c);
  for (size_t k = 0; k < n; ++k) EXPECT_NEAR(std::abs(c[k]), (k == 5 || k == n - 5) ? n / 2.0 : 0, 1e-10);
}

TEST(Welch, PowerOfASineIsItsMeanSquare) {
  // Parseval: the PSD integrates to the mean square, A^2 / 2 for a sine.
  const double fs = 100, f = 100.0 * 37 / 1024, amp = 3;
  std::vector<double> x(8192);
  for (size_t i = 0; i < x.size(); ++i) x[i] = amp * std::sin(2 * M_PI * f * double(i) / fs);
  const auto psd = welch_psd(x, fs, 1024, 0.5);
  double total = 0;
  for (double p : psd) total += p * fs / 1024;
  EXPECT_NEAR(total, amp * amp / 2, 1e-3 * amp * amp / 2);
  // Its peak sits in bin 37.
  EXPECT_EQ(std::max_element(psd.begin(), psd.end()) - psd.begin(), 37);
}

TEST(Pchip, ReproducesCubicsLinesAndDoesNotOvershoot) {
  const Pchip line({0, 1, 2, 4}, {1, 3, 5, 9});
  EXPECT_NEAR(line(0.5), 2, 1e-12);
  EXPECT_NEAR(line(3.3), 7.6, 1e-12);
  // Monotone data stay monotone and within the data (no overshoot).
  const Pchip step({0, 1, 2, 3}, {0, 0, 1, 1});
  for (double t = 0; t <= 3; t += 0.01) {
    EXPECT_GE(step(t), -1e-12);
    EXPECT_LE(step(t), 1 + 1e-12);
  }
}

TEST(Metrics, StraightRunAtAFixedOffsetFromTheCentreLine) {
  // The SPEC §5 corridor as committed: centre line y = 1.532 from x = 0.5 to 11.564.
  World w = read_world_file(std::string(DOME_SOURCE_DIR) + "/testdata/worlds/corridor.json");
  RunLogData log;
  const double offset = 0.3, v = 1.2, y = w.centre_line[0].y + offset;
  const double x0 = w.centre_line.front().x, x1 = w.centre_line.back().x;
  const double duration = (x1 - x0) / v;
  for (int i = 0; i <= 1000; ++i) {
    const double t = duration * i / 1000;
    log.records.push_back(rec(t, x0 + v * t, y, v, 72, 72));
  }
  const Metrics m = compute_metrics(log, w);
  EXPECT_NEAR(m.time_s, duration, 1e-12);
  EXPECT_NEAR(m.path_length_m, x1 - x0, 1e-9);
  EXPECT_NEAR(m.mean_speed_m_s, v, 1e-9);
  EXPECT_NEAR(m.max_speed_m_s, v, 1e-12);
  EXPECT_NEAR(m.mean_centre_distance_m, offset, 1e-9);
  EXPECT_EQ(m.collisions, 0u);
  EXPECT_EQ(m.ix, 0);
  EXPECT_TRUE(std::isnan(m.r_bfhf));  // no left-right power at all
}

TEST(Metrics, CircleAroundAStraightLineHasTheClosedFormArea) {
  // A path y = a sin(2 pi x / L) along a centre line of length L: mean |y|
  // over the line = 2a / pi (projection length = x).
  World w = hall_world();
  w.centre_line = {{1, 5}, {9, 5}};
  RunLogData log;
  const double a = 0.4, len = 8;
  for (int i = 0; i <= 4000; ++i) {
    const double x = 1 + len * i / 4000.0;
    log.records.push_back(rec(i * 0.01, x, 5 + a * std::sin(2 * M_PI * (x - 1) / len), 1, 50, 50));
  }
  EXPECT_NEAR(compute_metrics(log, w).mean_centre_distance_m, 2 * a / M_PI, 1e-5);
}

TEST(Metrics, SinusoidalControlAtKnownFrequencies) {
  // x = (left - right) / 2 = A sin(2 pi f1 t) + B sin(2 pi f2 t), f1 < 5 Hz < f2,
  // both on FFT bins: R_bfhf = A^2 / B^2, I_x = (A^2 + B^2) / 2.
  const double a = 10, b = 4, f1 = 100.0 * 20 / 1024, f2 = 100.0 * 150 / 1024;
  RunLogData log;
  for (int i = 0; i < 16384; ++i) {  // logged at 100 Hz
    const double t = i / 100.0;
    const double x = a * std::sin(2 * M_PI * f1 * t) + b * std::sin(2 * M_PI * f2 * t);
    log.records.push_back(rec(t, 5, 5, 0, 40 + x, 40 - x));
  }
  const Metrics m = compute_metrics(log, hall_world());
  EXPECT_NEAR(m.r_bfhf, a * a / (b * b), 1e-3 * a * a / (b * b));
  EXPECT_NEAR(m.ix, (a * a + b * b) / 2, 1e-2);
}

TEST(Metrics, ZeroOrderHoldResamplesAFasterLog) {
  // A 1 Hz square wave logged at 400 Hz, held at 100 Hz: I_x = A^2 exactly.
  RunLogData log;
  for (int i = 0; i < 4000; ++i) {
    const double t = i / 400.0, x = (static_cast<int>(std::floor(t)) % 2 ? -1 : 1) * 7.0;
    log.records.push_back(rec(t, 5, 5, 0, x, -x));
  }
  EXPECT_NEAR(compute_metrics(log, hall_world()).ix, 49, 1e-12);
  const auto held = zero_order_hold({0, 0.015, 0.03}, {1, 2, 3}, 100);
  EXPECT_EQ(held, (std::vector<double>{1, 1, 2, 3}));
}

TEST(Metrics, CountsTouchesAndMapsThemByPlace) {
  RunLogData log;
  for (int i = 0; i <= 100; ++i) log.records.push_back(rec(i * 0.1, 2.2, 3.3, 0, 0, 0));
  for (int k = 0; k < 3; ++k) log.touches.push_back({1.0 * k, 7.1, 2.6, "north wall"});
  const Metrics m = compute_metrics(log, hall_world());
  EXPECT_EQ(m.collisions, 3u);
  const PlaceMaps maps = place_maps(log, hall_world());
  EXPECT_EQ(maps.nx, 20);
  const size_t touch_cell = 5 * 20 + 14, stay_cell = 6 * 20 + 4;
  EXPECT_EQ(maps.collisions[touch_cell], 3);
  EXPECT_NEAR(maps.time_s[stay_cell], 10, 1e-9);
}

}  // namespace
}  // namespace dome::sim
