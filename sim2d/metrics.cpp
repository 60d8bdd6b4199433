#include "sim2d/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "projection/core/checks.h"
#include "projection/core/error.h"
#include "projection/core/text.h"

namespace dome::sim {
namespace {

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// Closest point of the polyline to p: (distance, arc length at the foot).
std::pair<double, double> project(const std::vector<Vec2>& line, const std::vector<double>& cum, Vec2 p) {
  double best = std::numeric_limits<double>::infinity(), at = 0;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 a = line[i], ab = line[i + 1] - a;
    const double len2 = dot(ab, ab);
    const double u = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0;
    const double d = norm(p - (a + u * ab));
    if (d < best) {
      best = d;
      at = cum[i] + u * std::sqrt(len2);
    }
  }
  return {best, at};
}

// Log records with strictly increasing time (touch and command lines repeat
// the time of the pose line before them).
void unique_times(const RunLogData& log, std::vector<double>* t, std::vector<double>* x,
                  std::vector<double>* y) {
  for (const auto& r : log.records) {
    if (!t->empty() && r.t <= t->back()) {
      x->back() = r.x;
      y->back() = r.y;
      continue;
    }
    t->push_back(r.t);
    x->push_back(r.x);
    y->push_back(r.y);
  }
}

}  // namespace

Pchip::Pchip(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
  const size_t n = t_.size();
  d_.assign(n, 0);
  if (n < 2) return;
  std::vector<double> h(n - 1), delta(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = t_[i + 1] - t_[i];
    delta[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  if (n == 2) {
    d_[0] = d_[1] = delta[0];
    return;
  }
  for (size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0) continue;  // a local extremum: flat
    const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
    d_[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);  // weighted harmonic mean
  }
  // Ends: the three-point formula, kept shape-preserving (as MATLAB's pchip).
  auto end = [](double h0, double h1, double d0, double d1) {
    double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (d * d0 <= 0)
      d = 0;
    else if (d0 * d1 <= 0 && std::abs(d) > std::abs(3 * d0))
      d = 3 * d0;
    return d;
  };
  d_[0] = end(h[0], h[1], delta[0], delta[1]);
  d_[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
}

double Pchip::operator()(double t) const {
  const size_t n = t_.size();
  if (n == 0) return nan();
  if (n == 1) return y_[0];
  size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  i = std::clamp<size_t>(i, 1, n - 1) - 1;
  const double h = t_[i + 1] - t_[i], s = (t - t_[i]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * y_[i] + h10 * h * d_[i] + h01 * y_[i + 1] + h11 * h * d_[i + 1];
}

double mean_centre_distance(const std::vector<double>& t, const std::vector<double>& x,
                            const std::vector<double>& y, const std::vector<Vec2>& line, double dt) {
  if (line.size() < 2 || t.size() < 2) return nan();
  std::vector<double> cum(line.size(), 0);
  for (size_t i = 1; i < line.size(); ++i) cum[i] = cum[i - 1] + norm(line[i] - line[i - 1]);
  const Pchip px(t, x), py(t, y);
  // Area = sum of distance x the centre-line length its foot sweeps
  // (trapezoids), so a path parallel to the line at offset o gives o times
  // the length covered.
  const int n = std::max(1, static_cast<int>(std::ceil((t.back() - t.front()) / dt)));
  double area = 0;
  auto prev = project(line, cum, {px(t.front()), py(t.front())});
  for (int k = 1; k <= n; ++k) {
    const double tk = t.front() + (t.back() - t.front()) * k / n;
    const auto cur = project(line, cum, {px(tk), py(tk)});
    area += 0.5 * (prev.first + cur.first) * std::abs(cur.second - prev.second);
    prev = cur;
  }
  return area / cum.back();
}

void fft(std::vector<std::complex<double>>* data) {
  auto& a = *data;
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * M_PI / static_cast<double>(len);
    for (size_t i = 0; i < n; i += len) {
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> w = std::polar(1.0, ang * static_cast<double>(k));
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

std::vector<double> welch_psd(const std::vector<double>& x, double fs, int n, double overlap) {
  const size_t nn = static_cast<size_t>(n);
  std::vector<double> psd(nn / 2 + 1, 0);
  if (x.empty()) return psd;
  const size_t seg = std::min(nn, x.size());
  std::vector<double> w(seg);
  double u = 0;
  for (size_t i = 0; i < seg; ++i) {
    w[i] = seg > 1 ? 0.54 - 0.46 * std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(seg - 1))
                   : 1;
    u += w[i] * w[i];
  }
  const size_t hop =
      std::max<size_t>(1, static_cast<size_t>(std::lround(static_cast<double>(seg) * (1 - overlap))));
  std::vector<std::complex<double>> buf(nn);
  int segments = 0;
  for (size_t start = 0; start + seg <= x.size(); start += hop) {
    std::fill(buf.begin(), buf.end(), 0.0);
    for (size_t i = 0; i < seg; ++i) buf[i] = x[start + i] * w[i];
    fft(&buf);
    for (size_t k = 0; k <= nn / 2; ++k) {
      double p = std::norm(buf[k]) / (fs * u);
      if (k != 0 && !(nn % 2 == 0 && k == nn / 2)) p *= 2;  // one-sided
      psd[k] += p;
    }
    ++segments;
  }
  for (double& p : psd) p /= segments;
  return psd;
}

std::vector<double> zero_order_hold(const std::vector<double>& t, const std::vector<double>& v, double hz) {
  std::vector<double> out;
  if (t.empty()) return out;
  const size_t n = static_cast<size_t>(std::floor((t.back() - t.front()) * hz + 1e-9)) + 1;
  out.reserve(n);
  size_t j = 0;
  for (size_t k = 0; k < n; ++k) {
    const double tk = t.front() + static_cast<double>(k) / hz;
    while (j + 1 < t.size() && t[j + 1] <= tk + 1e-12) ++j;
    out.push_back(v[j]);
  }
  return out;
}

void MetricsOptions::validate() const {
  if (fft_points < 8 || fft_points > kMaxFftPoints || (fft_points & (fft_points - 1)) != 0)
    reject("fft_points", "must be a power of two from 8 to " + std::to_string(kMaxFftPoints));
  require_positive(map_cell_m, "map_cell_m");
  require_positive(resample_hz, "resample_hz");
  if (resample_hz > kMaxResampleHz) reject("resample_hz", "must be at most " + number_text(kMaxResampleHz) + " Hz");
  if (!(overlap >= 0 && overlap < 1)) reject("overlap", "must lie in [0, 1)");
  if (!(low_band_hz > 0 && high_band_hz > low_band_hz))
    reject("low_band_hz", "need 0 < low_band_hz < high_band_hz");
  require_positive(path_sample_s, "path_sample_s");
  if (path_sample_s < kMinPathSampleS) reject("path_sample_s", "must be at least " + number_text(kMinPathSampleS) + " s");
}

Metrics compute_metrics(const RunLogData& log, const World& world, const MetricsOptions& o) {
  o.validate();
  Metrics m;
  if (log.records.empty()) throw InputError("", 0, "log", "the run log has no records");
  m.time_s = log.records.back().t - log.records.front().t;
  // The control is resampled and the path sampled over the whole span: a
  // log whose times span years (a typo, a corrupted file) is refused here
  // rather than becoming billions of samples.
  constexpr double kMaxSamples = 1e8;
  const double samples = m.time_s * std::max(o.resample_hz, 1 / o.path_sample_s);
  if (!(samples <= kMaxSamples)) {
    throw InputError("", 0, "log",
                     "the run log spans " + number_text(m.time_s) + " s, which would be " + number_text(samples) +
                         " samples (limit " + number_text(kMaxSamples) + ")");
  }
  m.collisions = log.touches.size();
  std::vector<double> t, x, y;
  unique_times(log, &t, &x, &y);
  for (const auto& r : log.records) m.max_speed_m_s = std::max(m.max_speed_m_s, std::abs(r.v));
  if (t.size() >= 2) {
    const Pchip px(t, x), py(t, y);
    const int n = std::max(1, static_cast<int>(std::ceil((t.back() - t.front()) / o.path_sample_s)));
    double len = 0, x0 = px(t.front()), y0 = py(t.front());
    for (int k = 1; k <= n; ++k) {
      const double tk = t.front() + (t.back() - t.front()) * k / n, x1 = px(tk), y1 = py(tk);
      len += std::hypot(x1 - x0, y1 - y0);
      x0 = x1;
      y0 = y1;
    }
    m.path_length_m = len;
  }
  m.mean_speed_m_s = m.time_s > 0 ? m.path_length_m / m.time_s : 0;
  m.mean_centre_distance_m = mean_centre_distance(t, x, y, world.centre_line, o.path_sample_s);
  // Left-right component of the control, zero-order held at 100 Hz.
  std::vector<double> tc, xc;
  for (const auto& r : log.records) {
    const double xr = (r.left - r.right) / 2;
    if (!tc.empty() && r.t <= tc.back()) {
      xc.back() = xr;
      continue;
    }
    tc.push_back(r.t);
    xc.push_back(xr);
  }
  const auto xs = zero_order_hold(tc, xc, o.resample_hz);
  double sum2 = 0;
  for (double v : xs) sum2 += v * v;
  m.ix = xs.empty() ? 0 : sum2 / static_cast<double>(xs.size());
  const auto psd = welch_psd(xs, o.resample_hz, o.fft_points, o.overlap);
  double low = 0, high = 0;
  for (size_t k = 1; k < psd.size(); ++k) {
    const double f = o.resample_hz * static_cast<double>(k) / o.fft_points;
    if (f <= o.low_band_hz)
      low += psd[k];
    else if (f <= o.high_band_hz)
      high += psd[k];
  }
  m.r_bfhf = high > 0 ? low / high : nan();
  return m;
}

nlohmann::json to_json(const Metrics& m) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"time_s", m.time_s},
          {"collisions", m.collisions},
          {"mean_speed_m_s", m.mean_speed_m_s},
          {"max_speed_m_s", m.max_speed_m_s},
          {"path_length_m", m.path_length_m},
          {"mean_centre_distance_m", num(m.mean_centre_distance_m)},
          {"ix", m.ix},
          {"r_bfhf", num(m.r_bfhf)}};
}

PlaceMaps place_maps(const RunLogData& log, const World& world, const MetricsOptions& o) {
  o.validate();
  PlaceMaps p;
  p.cell_m = o.map_cell_m;
  p.origin = world.min;
  // Counted in doubles first: a fine cell over a large world must not
  // overflow an int or fill the memory.
  const double nx = std::ceil((world.max.x - world.min.x) / p.cell_m);
  const double ny = std::ceil((world.max.y - world.min.y) / p.cell_m);
  if (!(nx * ny <= MetricsOptions::kMaxMapCells)) {
    throw InputError("", 0, "map_cell_m",
                     "cells of " + number_text(p.cell_m) + " m over the world's " +
                         number_text(world.max.x - world.min.x) + " x " + number_text(world.max.y - world.min.y) +
                         " m make " + number_text(nx * ny) + " map cells, more than the limit of " +
                         number_text(MetricsOptions::kMaxMapCells) + "; use larger cells");
  }
  p.nx = std::max(1, static_cast<int>(nx));
  p.ny = std::max(1, static_cast<int>(ny));
  const size_t cells = static_cast<size_t>(p.nx) * static_cast<size_t>(p.ny);
  p.time_s.assign(cells, 0);
  p.collisions.assign(cells, 0);
  p.mean_abs_x.assign(cells, 0);
  auto cell = [&](double x, double y) -> long {
    // A touch on the boundary wall counts in the edge cell.
    const int i = std::clamp(static_cast<int>(std::floor((x - p.origin.x) / p.cell_m)), 0, p.nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((y - p.origin.y) / p.cell_m)), 0, p.ny - 1);
    return static_cast<long>(j) * p.nx + i;
  };
  for (size_t k = 0; k + 1 < log.records.size(); ++k) {
    const auto& r = log.records[k];
    const double dt = log.records[k + 1].t - r.t;
    const long c = cell(r.x, r.y);
    if (c < 0) continue;
    p.time_s[static_cast<size_t>(c)] += dt;
    p.mean_abs_x[static_cast<size_t>(c)] += dt * std::abs(r.left - r.right) / 2;
  }
  for (size_t c = 0; c < cells; ++c)
    if (p.time_s[c] > 0) p.mean_abs_x[c] /= p.time_s[c];
  for (const auto& t : log.touches) {
    const long c = cell(t.x, t.y);
    if (c >= 0) p.collisions[static_cast<size_t>(c)] += 1;
  }
  return p;
}

nlohmann::json to_json(const PlaceMaps& m) {
  return {{"nx", m.nx},
          {"ny", m.ny},
          {"cell_m", m.cell_m},
          {"origin", {m.origin.x, m.origin.y}},
          {"time_s", m.time_s},
          {"collisions", m.collisions},
          {"mean_abs_x", m.mean_abs_x}};
}

}  // namespace dome::sim
