// Speed of the front end's headless loop (issue 9: 120 fps or more at
// 1024 x 768 from five 512^2 faces with physics and logging; 30 or more at
// 4096 x 3072). Run: build/bin/bench_drive. Wall time (UseRealTime) is what
// counts; the process CPU time shows how much of both cores the loop used.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

#include "apps/drive/drive_session.h"
#include "apps/render/cpu_renderer.h"
#include "apps/render/sim_scene.h"
#include "apps/render/texel_spans.h"
#include "projection/sweet_spot.h"
#include "projection/warp_table.h"
#include "sim2d/world.h"

namespace {

using dome::drive::DriveOptions;
using dome::drive::DriveSession;

DriveOptions loop_options(int width, int height, int face_px) {
  DriveOptions o;
  o.world = "track";
  o.face_px = face_px;
  o.frame = dome::FrameGeometry::circle_spanning_width(width, height);
  o.log_path = (std::filesystem::temp_directory_path() / "bench_drive_run.csv").string();
  return o;
}

// One frame of `dome drive --headless`: 1/60 s of physics (logged every
// step), render five faces, stitch, HUD. The chair drives and turns, so the
// view changes every frame.
void run_loop(benchmark::State& state, const DriveOptions& o) {
  DriveSession s(o);
  s.command(dome::sim::control::Command::kForward);
  s.command(dome::sim::control::Command::kLeft);
  s.advance(1.0 / 60);
  s.render();  // the first frame builds the chair's texel cache: not a loop frame
  double physics = 0, render = 0, stitch = 0, hud = 0;
  for (auto _ : state) {
    s.advance(1.0 / 60);
    benchmark::DoNotOptimize(s.render().data);
    const auto& t = s.times();
    physics += t.physics_ms, render += t.render_ms, stitch += t.stitch_ms, hud += t.hud_ms;
  }
  state.SetItemsProcessed(state.iterations());  // items/s = frames per second
  // Mean wall time per stage (ms) over the measured frames.
  const double k = 1.0 / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["physics_ms"] = physics * k;
  state.counters["render_ms"] = render * k;
  state.counters["stitch_ms"] = stitch * k;
  state.counters["hud_ms"] = hud * k;
}

// The headless loop at three sizes (width, height, face size), as docs/PERFORMANCE.md reports it.
void BM_HeadlessLoop(benchmark::State& state, int width, int height, int face_px) {
  run_loop(state, loop_options(width, height, face_px));
}
BENCHMARK_CAPTURE(BM_HeadlessLoop, 1024x768_Faces512, 1024, 768, 512)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HeadlessLoop, 4096x3072_Faces512, 4096, 3072, 512)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HeadlessLoop, 4096x3072_Faces1024, 4096, 3072, 1024)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
// The renderer alone: five 512^2 faces of the track.
void BM_RenderFiveFaces512(benchmark::State& state) {
  const dome::sim::World world = dome::sim::builtin_world("track");
  dome::render::RenderOptions ro;
  ro.face_px = 512;
  ro.threads = static_cast<int>(state.range(0));
  dome::render::CpuRenderer r(dome::render::scene_from_world(world), ro);
  dome::CubeFaces faces(512, CV_8UC3);
  dome::render::EyePose pose{world.start().x, world.start().y, world.start().heading, 1.2};
  for (auto _ : state) {
    pose.heading_rad += 0.01;
    r.render(pose, &faces);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderFiveFaces512)
    ->Arg(1)
    ->Arg(0)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// The renderer as the loop runs it: only the texels the 1024 x 768 SPIClops
// stitcher reads (apps/render/texel_spans.h). Arg: threads (1, or 0 = pool).
void BM_RenderFiveFaces512_SpiclopsSpans(benchmark::State& state) {
  const dome::sim::World world = dome::sim::builtin_world("track");
  dome::render::RenderOptions ro;
  ro.face_px = 512;
  ro.threads = static_cast<int>(state.range(0));
  dome::render::CpuRenderer r(dome::render::scene_from_world(world), ro);
  const dome::SweetSpotViewMap view(dome::FrameGeometry{}, dome::SweetSpotSettings{0.43, -0.28, 0, -0.6});
  const dome::render::TexelSpans spans = dome::render::texels_read_by(dome::WarpTable::build(view, 512));
  r.set_texel_spans(spans);
  dome::CubeFaces faces(512, CV_8UC3);
  dome::render::EyePose pose{world.start().x, world.start().y, world.start().heading, 1.2};
  r.render(pose, &faces);  // builds the chair's texel cache
  for (auto _ : state) {
    pose.heading_rad += 0.01;
    r.render(pose, &faces);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["texel_fraction"] = static_cast<double>(spans.texel_count()) / (6.0 * 512 * 512);
}
BENCHMARK(BM_RenderFiveFaces512_SpiclopsSpans)
    ->Arg(1)
    ->Arg(0)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
