// Stitcher speed (issue 3): per frame against the bare cv::remap floor, our
// kernel's scalar and AVX2 paths, and the warp-table build (target: under
// 50 ms at 1024 x 768).
// Run: build/bin/bench_stitch; apps/scripts/bench_stitch.sh adds ffmpeg.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "projection/remap_kernel.h"
#include "projection/stitcher.h"
#include "projection/test_faces.h"

namespace {

const dome::SweetSpotSettings kSettings{0.43, -0.28, 0.0, -0.6};

// Args: width, height, threads.
// The frames of docs/PERFORMANCE.md (args: width, height, threads), in ms of real time.
void frame_sizes_and_threads(benchmark::internal::Benchmark* b) {
  for (const auto& [w, h] : {std::pair{1024, 768}, std::pair{4096, 3072}})
    for (const int threads : {1, 2}) b->Args({w, h, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

void BM_Stitch(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(2)));
  const dome::SweetSpotViewMap view(
      dome::FrameGeometry::circle_spanning_width(state.range(0), state.range(1)), kSettings);
  dome::StitchOptions o;
  o.threads = static_cast<int>(state.range(2));
  const dome::Stitcher stitcher(dome::WarpTable::build(view, 512), o);
  dome::CubeFaces faces = dome::smooth_faces(512);
  cv::Mat out;
  for (auto _ : state) stitcher.stitch(faces, out);
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_Stitch)->Apply(frame_sizes_and_threads);

void BM_BareRemap(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(2)));
  const dome::SweetSpotViewMap view(
      dome::FrameGeometry::circle_spanning_width(state.range(0), state.range(1)), kSettings);
  const dome::WarpTable t = dome::WarpTable::build(view, 512);
  dome::CubeFaces faces = dome::smooth_faces(512);
  faces.refresh_borders(cv::Scalar::all(0));
  cv::Mat out;
  for (auto _ : state) {
    cv::remap(faces.atlas(), out, t.bilinear_xy(), t.bilinear_frac(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar::all(0));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_BareRemap)->Apply(frame_sizes_and_threads);

// Our kernel alone on one thread, each path (args: width, height, path
// 0 = scalar, 1 = the best this CPU has): what the AVX2 path buys.
void BM_KernelPath(benchmark::State& state) {
  const dome::SweetSpotViewMap view(
      dome::FrameGeometry::circle_spanning_width(state.range(0), state.range(1)), kSettings);
  const dome::WarpTable t = dome::WarpTable::build(view, 512);
  const dome::PackedWarp w =
      dome::pack_warp(t.bilinear_xy(), t.bilinear_frac(), dome::CubeFaces::atlas_size(512),
                      static_cast<short>(dome::WarpTable::kBackground));
  dome::CubeFaces faces = dome::smooth_faces(512);
  faces.refresh_borders(cv::Scalar::all(0));
  cv::Mat out(w.height, w.width, faces.type());
  const uint8_t bg[4] = {0, 0, 0, 255};
  const dome::RemapPath path = state.range(2) ? dome::best_remap_path() : dome::RemapPath::kScalar;
  state.SetLabel(dome::remap_path_name(path));
  for (auto _ : state) dome::remap_rows(w, faces.atlas(), bg, out, 0, w.height, path);
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_KernelPath)
    ->Args({1024, 768, 0})
    ->Args({1024, 768, 1})
    ->Args({4096, 3072, 0})
    ->Args({4096, 3072, 1})
    ->Unit(benchmark::kMillisecond);

// Packing the warp table for the kernel (the Stitcher constructor's extra
// work over WarpTable::build).
void BM_PackWarp(benchmark::State& state) {
  cv::setNumThreads(1);
  const dome::SweetSpotViewMap view(
      dome::FrameGeometry::circle_spanning_width(state.range(0), state.range(1)), kSettings);
  const dome::WarpTable t = dome::WarpTable::build(view, 512);
  for (auto _ : state) {
    benchmark::DoNotOptimize(dome::pack_warp(t.bilinear_xy(), t.bilinear_frac(),
                                             dome::CubeFaces::atlas_size(512),
                                             static_cast<short>(dome::WarpTable::kBackground), 1));
  }
}
BENCHMARK(BM_PackWarp)->Args({1024, 768})->Args({4096, 3072})->Unit(benchmark::kMillisecond);

void BM_RingRefresh(benchmark::State& state) {
  dome::CubeFaces faces = dome::smooth_faces(static_cast<int>(state.range(0)));
  for (auto _ : state) faces.refresh_borders(cv::Scalar::all(0));
}
BENCHMARK(BM_RingRefresh)->Arg(512)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_WarpTableBuild(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const dome::SweetSpotViewMap view(dome::FrameGeometry{}, kSettings);
  for (auto _ : state)
    benchmark::DoNotOptimize(dome::WarpTable::build(view, 512, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_WarpTableBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
