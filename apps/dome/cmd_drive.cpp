// dome drive: drive the simulated chair on the dome (SPEC §11, issue 9):
// the SDL2 front end with the operator window, or --headless, which renders,
// stitches and writes frames without a display and reports the frame rate.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "apps/drive/drive_session.h"
#include "apps/drive/headless.h"
#include "apps/drive/sdl_front_end.h"
#include "apps/drive/subject_profile.h"
#include "calib/lens_file.h"
#include "optimise/mount_positions.h"
#include "optimise/subject_profile.h"
#include "projection/dome_profile.h"
#include "projection/error.h"
#include "projection/lens_model.h"
#include "sim2d/error.h"

namespace dome::cli {
namespace {

struct DriveArgs {
  drive::DriveOptions drive;
  std::string settings = "0.43,-0.28,0,-0.6";
  std::string display = "dome";
  std::string control = "keypad";
  std::string profile;
  // Exact mode without a `dome subject` profile (SPEC §7b).
  std::string lens, setup, dome_profile;
  double eye_distance = std::nan("");
  bool no_hud = false;
  bool headless = false;
  int frames = 0;  // 0: headless 120, windowed until closed
  std::string out;
  int save_every = 0;
  std::string commands;
  double command_interval_s = 1.0;
  double frame_dt_s = 1.0 / 60;
  int screen = 0;
  bool windowed = false;
  bool no_operator = false;
  std::string screenshot;
  bool json = false;
};

// True if the file is a profile of `dome subject` ("format": "dome-subject");
// anything unreadable is left to the readers, which say what is wrong.
bool is_dome_subject_profile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("format") && j["format"] == "dome-subject";
}

// A lens file named in a profile: as given, or beside the profile.
std::string resolve_beside(const std::string& file, const std::string& profile) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || std::filesystem::exists(p)) return file;
  const std::filesystem::path beside = std::filesystem::path(profile).parent_path() / p;
  return std::filesystem::exists(beside) ? beside.string() : file;
}

// The calibrated lens of a lens file, checked against the drive's frame.
std::shared_ptr<const LensModel> lens_for_frame(const LensFile& lens, const FrameGeometry& frame,
                                                const std::string& file, const std::string& field) {
  if (!(lens.frame == frame))
    throw InputError(file, 0, field,
                     "the lens is calibrated for " + std::to_string(lens.frame.width) + " x " +
                         std::to_string(lens.frame.height) + " frames, this display is " +
                         std::to_string(frame.width) + " x " + std::to_string(frame.height) +
                         "; pass matching --width/--height/--circle-*");
  return lens.lens;
}

// Exact mode from a `dome subject` profile: its lens file and setup, or its
// mount readings with the ideal lens; the eye from its eye level and distance.
drive::ExactDisplay exact_from_subject(const dome::SubjectProfile& p, const DomeProfile& dome,
                                       const FrameGeometry& frame, const std::string& path) {
  drive::ExactDisplay x;
  x.dome = dome;
  if (!p.lens_file.empty()) {
    const LensFile lens = read_lens_file(resolve_beside(p.lens_file, path));
    x.lens = lens_for_frame(lens, frame, path, "lens.file");
    if (!p.mount) x.pose = lens.setup(p.setup).pose;
  } else {
    x.lens = std::make_shared<IdealLensModel>(frame);
  }
  if (p.mount) x.pose = lens_pose_from_mount(dome, p.mount->bar_m, p.mount->rail_m, p.mount->pitch_deg);
  if (!p.mount && p.lens_file.empty())
    throw InputError(path, 0, "lens", "the profile names neither a lens file and setup nor mount readings");
  x.eye_m = subject_eye(dome, p.eye_level_m, x.pose, p.eye_distance_m);
  return x;
}

void run_drive(DriveArgs& a) {
  drive::DriveOptions& o = a.drive;
  o.settings = SweetSpotSettings::parse(a.settings);
  o.display = drive::display_mode_from_name(a.display);
  o.control = drive::control_mode_from_name(a.control);
  o.hud = !a.no_hud;
  const DomeProfile dome = a.dome_profile.empty() ? DomeProfile{} : read_dome_profile(a.dome_profile);
  if (!a.profile.empty() && is_dome_subject_profile(a.profile)) {
    if (!a.lens.empty()) throw InputError("", 0, "--lens", "give either --profile or --lens, not both");
    const dome::SubjectProfile p = dome::read_subject_profile(a.profile);
    o.eye_height_m = p.eye_level_m;
    o.settings = p.settings;
    try {
      o.exact = exact_from_subject(p, dome, o.frame, a.profile);  // another frame size: exit 2 in exact mode
    } catch (const InputError& e) {
      if (o.display == drive::DisplayMode::kExact) throw;
      // SPIClops or perspective need only the profile's settings: carry on.
      std::cerr << "dome drive: " << e.what() << "; exact mode unavailable, carrying on\n";
    }
  } else if (!a.profile.empty()) {
    const drive::SubjectProfile p = drive::read_subject_profile(a.profile);
    drive::check_profile_frame(p, o.frame, a.profile);  // another frame size: exit 2
    o.eye_height_m = p.eye_height_m;
    o.settings = p.settings;
  }
  if (!a.lens.empty()) {
    if (a.setup.empty())
      throw InputError("", 0, "--setup", "--lens needs --setup NAME, a survey setup of the lens file");
    const LensFile lens = read_lens_file(a.lens);
    drive::ExactDisplay x;
    x.dome = dome;
    x.lens = lens_for_frame(lens, o.frame, a.lens, "frame");
    x.pose = lens.setup(a.setup).pose;
    x.eye_m = subject_eye(dome, o.eye_height_m, x.pose,
                          std::isfinite(a.eye_distance) ? a.eye_distance : dome.eye_behind_lens_m);
    o.exact = x;
  } else if (!a.setup.empty()) {
    throw InputError("", 0, "--setup", "--setup needs --lens L.json");
  }
  if (a.frames < 0) throw InputError("", 0, "--frames", "must be >= 0");
  if (a.save_every < 0) throw InputError("", 0, "--save-every", "must be >= 0");
  if (!(a.frame_dt_s > 0 && a.frame_dt_s <= 1)) throw InputError("", 0, "--frame-dt", "must be in (0, 1] s");
  if (!(a.command_interval_s > 0)) throw InputError("", 0, "--command-interval", "must be positive");
  const auto schedule = drive::command_schedule(a.commands, a.command_interval_s);
  if (a.headless && a.out.empty())
    throw InputError("", 0, "--out", "--headless needs --out DIR for its frames");
  if (!a.out.empty() && std::filesystem::exists(a.out) && !std::filesystem::is_directory(a.out))
    throw InputError(a.out, 0, "--out", "exists and is not a folder");
  o.validate();

  if (!a.headless) {
    drive::FrontEndOptions f;
    f.screen = a.screen;
    f.fullscreen = !a.windowed;
    f.operator_window = !a.no_operator;
    f.max_frames = a.frames;
    f.frame_dt_s = a.frame_dt_s;
    f.screenshot = a.screenshot;
    f.profile_path = a.profile;
    f.commands = schedule;
    const drive::FrontEndResult r = drive::run_front_end(o, f, &std::cerr);
    print_summary({{"frames", r.frames},
                   {"fps", r.fps},
                   {"collisions", r.collisions},
                   {"sim_seconds", r.sim_s},
                   {"display", a.display},
                   {"control", drive::control_mode_name(r.control)},
                   {"log", o.log_path}},
                  a.json);
    return;
  }

  drive::DriveSession session(o);
  drive::HeadlessOptions h;
  h.frames = a.frames > 0 ? a.frames : 120;
  h.frame_dt_s = a.frame_dt_s;
  h.out_dir = a.out;
  h.save_every = a.save_every;
  h.commands = schedule;
  const drive::HeadlessResult r = drive::run_headless(session, h);
  const auto& pose = session.state().pose;
  print_summary(
      {{"fps", r.fps},
       {"frames", r.frames},
       {"ms_per_frame", r.frames > 0 ? 1000.0 * r.loop_s / r.frames : 0.0},
       {"physics_ms", r.physics_ms},
       {"render_ms", r.render_ms},
       {"stitch_ms", r.stitch_ms},
       {"hud_ms", r.hud_ms},
       {"write_seconds", r.write_s},
       {"sim_seconds", r.sim_s},
       {"collisions", r.collisions},
       {"final_pose", {pose.x, pose.y, pose.heading}},
       {"face_px", o.face_px},
       {"width", o.frame.width},
       {"height", o.frame.height},
       {"world", session.world().name},
       {"display", a.display},
       {"eye_m", o.exact ? nlohmann::json{o.exact->eye_m.x(), o.exact->eye_m.y(), o.exact->eye_m.z()}
                         : nlohmann::json(nullptr)},
       {"settings", {o.settings.ey, o.settings.ez, o.settings.ly, o.settings.lz}},
       {"written", r.written},
       {"log", o.log_path}},
      a.json);
}

}  // namespace

void add_drive_command(CLI::App& app) {
  auto a = std::make_shared<DriveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "drive",
      "Drive the simulated wheelchair on the dome: SDL2 front end (dome window full screen, HUD, collision "
      "sound, "
      "operator window), or --headless to render, stitch and write frames without a display");
  drive::DriveOptions& o = a->drive;
  cmd->add_flag("--headless", a->headless,
                "No display: render, stitch and write frames, report the frame rate");
  cmd->add_option("--frames", a->frames, "Frames to run (headless default 120; windowed 0 = until closed)");
  cmd->add_option("--out", a->out, "Folder for frames (headless; created if missing)");
  cmd->add_option("--save-every", a->save_every, "Write every k-th frame; 0 = only the last")
      ->capture_default_str();
  cmd->add_option("--world", o.world, "World: hall, track, corridor or a world JSON file")
      ->capture_default_str();
  cmd->add_option("--start", o.start, "Named start of the world (default: the world's)");
  cmd->add_option("--eye-height", o.eye_height_m, "Eye height above the floor, m")->capture_default_str();
  cmd->add_option("--face-px", o.face_px, "Cube face size, texels")->capture_default_str();
  cmd->add_option("--width", o.frame.width, "Frame width, px")->capture_default_str();
  cmd->add_option("--height", o.frame.height, "Frame height, px")->capture_default_str();
  cmd->add_option("--circle-cx", o.frame.centre_x_px, "Image-circle centre x, px")->capture_default_str();
  cmd->add_option("--circle-cy", o.frame.centre_y_px, "Image-circle centre y from the top, px")
      ->capture_default_str();
  cmd->add_option("--circle-radius", o.frame.radius_px, "Image-circle radius, px")->capture_default_str();
  cmd->add_option("--settings", a->settings, "EY,EZ,LY,LZ (dome radii; --settings=... for a leading minus)")
      ->capture_default_str();
  cmd->add_option(
      "--profile", a->profile,
      "Subject profile: the front end's (eye height, settings, frame) or one of `dome subject` (eye, "
      "settings and the lens for --display exact); overrides --eye-height and --settings");
  cmd->add_option(
         "--display", a->display,
         "dome (SPIClops mode), exact (calibrated lens, pose and eye: needs a `dome subject` profile or "
         "--lens/--setup) or perspective (ordinary monitor)")
      ->capture_default_str();
  cmd->add_option("--lens", a->lens,
                  "Exact mode: lens file from `dome lens fit` (with --setup; eye at --eye-height)");
  cmd->add_option("--setup", a->setup, "Exact mode: survey setup of --lens whose pose places the lens");
  cmd->add_option("--eye-distance", a->eye_distance,
                  "Exact mode with --lens: eye behind the lens, m (default the dome profile's)");
  cmd->add_option("--dome-profile", a->dome_profile,
                  "Exact mode: dome profile JSON (default the VisionStation)");
  cmd->add_option("--hfov", o.perspective_hfov_deg,
                  "Horizontal field of view of the perspective view, degrees")
      ->capture_default_str();
  cmd->add_option("--control", a->control, "keypad (8/4/6/2/5, arrows), joystick or tcp")
      ->capture_default_str();
  cmd->add_option("--tcp-port", o.tcp_port, "Port of the TCP interface with --control tcp (0 = any free)")
      ->capture_default_str();
  cmd->add_option("--speed-scale", o.joystick.speed_scale, "Joystick speed scale in [0, 1]")
      ->capture_default_str();
  cmd->add_option("--dead-zone", o.dead_zone, "Joystick dead zone, fraction of full deflection")
      ->capture_default_str();
  cmd->add_option("--commands", a->commands, "Keypad commands to issue, letters F,B,L,R,S (SPEC §11)");
  cmd->add_option("--command-interval", a->command_interval_s, "Seconds between those commands")
      ->capture_default_str();
  cmd->add_option("--frame-dt", a->frame_dt_s, "Simulated seconds per frame")->capture_default_str();
  cmd->add_option("--log", o.log_path, "Run log CSV (SPEC §10)");
  cmd->add_flag("--no-hud", a->no_hud, "No controller state, speed and collision counter on the frame");
  cmd->add_flag("--cue-arrow", o.cue_arrow, "Show the thesis's compass cue arrow");
  cmd->add_option("--threads", o.threads, "Threads for rendering and stitching (0 = every core)")
      ->capture_default_str();
  cmd->add_option("--screen", a->screen, "Display index for the dome window")->capture_default_str();
  cmd->add_flag("--windowed", a->windowed, "Dome output in a window instead of full screen");
  cmd->add_flag("--no-operator", a->no_operator, "No operator (Dear ImGui) window");
  cmd->add_option("--screenshot", a->screenshot,
                  "Windowed: save the dome window's last frame as PNG on exit");
  add_json_flag(*cmd, &a->json);
  cmd->callback([a] {
    try {
      run_drive(*a);
    } catch (const dome::sim::InputError& e) {
      // sim2d's bad input (world, start) is bad input here too: exit 2.
      throw InputError(e.file(), e.line(), e.field(), e.message());
    }
  });
}

}  // namespace dome::cli
