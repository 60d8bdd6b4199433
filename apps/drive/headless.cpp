#include "apps/drive/headless.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "projection/core/atomic_file.h"
#include "projection/core/error.h"
#include "projection/image_file.h"

namespace dome::drive {

std::vector<std::pair<double, sim::control::Command>> command_schedule(const std::string& letters,
                                                                       double interval_s,
                                                                       const std::string& field) {
  std::vector<std::pair<double, sim::control::Command>> out;
  double t = 0;
  for (const sim::control::Command c : sim::control::parse_command_list(letters, field)) {
    out.emplace_back(t, c);
    t += interval_s;
  }
  return out;
}

void HeadlessOptions::validate() const {
  if (frames < 0 || frames > kMaxFrames)
    throw InputError("", 0, "frames",
                     "must lie in [0, " + std::to_string(kMaxFrames) + "], got " + std::to_string(frames));
  if (save_every < 0) throw InputError("", 0, "save_every", "must be >= 0");
  if (!(frame_dt_s > 0 && frame_dt_s <= 1)) throw InputError("", 0, "frame_dt_s", "must be in (0, 1] s");
}

HeadlessResult run_headless(DriveSession& session, const HeadlessOptions& o) {
  o.validate();
  using clock = std::chrono::steady_clock;
  HeadlessResult r;
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (!std::filesystem::is_directory(o.out_dir, ec))
      throw InputError(o.out_dir, 0, "out_dir", "cannot create this folder");
  }
  // The frames appear together when the run ends; a run stopped before has
  // written none (its temporaries are swept by the next run).
  OutputSet outputs;
  size_t next_command = 0;
  double sum_phys = 0, sum_render = 0, sum_stitch = 0, sum_hud = 0, write_s = 0;
  const auto start = clock::now();
  for (int i = 0; i < o.frames; ++i) {
    while (next_command < o.commands.size() && o.commands[next_command].first <= session.state().t + 1e-9)
      session.command(o.commands[next_command++].second);
    session.advance(o.frame_dt_s);
    const cv::Mat& frame = session.render();
    const StageTimes& t = session.times();
    sum_phys += t.physics_ms, sum_render += t.render_ms, sum_stitch += t.stitch_ms, sum_hud += t.hud_ms;
    const bool save = !o.out_dir.empty() &&
                      (o.save_every > 0 ? i % o.save_every == 0 || i == o.frames - 1 : i == o.frames - 1);
    if (save) {
      const auto w0 = clock::now();
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", i);
      const std::string path = (std::filesystem::path(o.out_dir) / name).string();
      write_image(outputs.add(path), frame);
      r.written.push_back(path);
      write_s += std::chrono::duration<double>(clock::now() - w0).count();
    }
  }
  outputs.commit();
  const double total = std::chrono::duration<double>(clock::now() - start).count();
  r.frames = o.frames;
  r.write_s = write_s;
  r.loop_s = total - write_s;
  r.fps = r.loop_s > 0 ? o.frames / r.loop_s : 0;
  if (o.frames > 0) {
    r.physics_ms = sum_phys / o.frames;
    r.render_ms = sum_render / o.frames;
    r.stitch_ms = sum_stitch / o.frames;
    r.hud_ms = sum_hud / o.frames;
  }
  r.sim_s = session.state().t;
  r.collisions = session.collisions();
  return r;
}

}  // namespace dome::drive
