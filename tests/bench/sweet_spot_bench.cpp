// Throughput of the sweet-spot map (issue: 10 million points per second on
// one core). Run: build/bin/bench_projection
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "projection/sweet_spot.h"

namespace {

std::vector<Eigen::Vector2d> random_pixels(size_t n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0, 1024), y(0, 768);
  std::vector<Eigen::Vector2d> p(n);
  for (auto& q : p) q = {x(rng), y(rng)};
  return p;
}

const dome::SweetSpotSettings kSettings{0.43, -0.28, 0.0, -0.6};

// Both directions of the map over 65536 random pixels (items: pixels).
template <bool kInverse>
void BM_SweetSpotMap(benchmark::State& state) {
  const dome::SweetSpotMap map(dome::FrameGeometry{}, kSettings);
  const auto points = random_pixels(1 << 16);
  for (auto _ : state) {
    for (const auto& p : points)
      benchmark::DoNotOptimize(kInverse ? map.reference_from_frame(p) : map.frame_from_reference(p));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK_TEMPLATE(BM_SweetSpotMap, false)->Name("BM_FrameFromReference");
BENCHMARK_TEMPLATE(BM_SweetSpotMap, true)->Name("BM_ReferenceFromFrame");

}  // namespace
