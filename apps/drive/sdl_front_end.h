#pragma once
// The SDL2 front end: the dome window (full screen on a chosen display, or a
// window), keyboard / game controller / joystick / TCP input, the HUD, a
// sound on each collision (generated, SDL audio), and the Dear ImGui
// operator window (world, start, control mode, subject profile, start /
// stop / reset, top-down map with the trajectory, live EY, EZ, LY, LZ).
//
// Keys (dome or operator window, unless a text field has focus):
//   keypad 8 / up = FORWARD, 2 / down = REVERSE, 4 / left = LEFT,
//   6 / right = RIGHT, 5 / space = STOP; R = reset; Esc = quit.
//
// What is missing is said in one line on `notes` and the front end carries
// on where it can: no joystick -> keyboard; no audio -> silent. No display
// (or a display index that does not exist) throws InputError: the caller
// exits 2 and suggests --headless.

#include <SDL2/SDL.h>

#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/drive/drive_session.h"
#include "apps/drive/operator_panel.h"

namespace dome::drive {

struct FrontEndOptions {
  int screen = 0;                // display index of the dome window
  bool fullscreen = true;        // the dome window covers that display
  bool operator_window = true;   // the Dear ImGui window
  int max_frames = 0;            // stop after this many frames; 0 = until closed
  double frame_dt_s = 1.0 / 60;  // simulated time per frame
  std::string screenshot;        // PNG of the dome window's last frame, written on exit ("" = none)
  bool capture = false;          // read the dome window back every frame (screenshot() for tests)
  std::string profile_path;      // subject profile the operator window loads and saves
  std::vector<std::pair<double, sim::control::Command>> commands;  // scripted keypad commands

  // Throws InputError naming the field: screen and max_frames >= 0, the frame
  // time in (0, 1] s.
  void validate() const;
};

struct FrontEndResult {
  int frames = 0;
  double fps = 0;
  size_t collisions = 0;
  double sim_s = 0;
  ControlMode control = ControlMode::kKeypad;  // after any fallback
};

class SdlFrontEnd {
 public:
  SdlFrontEnd(const DriveOptions& drive, const FrontEndOptions& options, std::ostream* notes);
  ~SdlFrontEnd();
  SdlFrontEnd(const SdlFrontEnd&) = delete;
  SdlFrontEnd& operator=(const SdlFrontEnd&) = delete;

  // One frame: events, input, simulation (unless stopped), render,
  // present. False once the user quit or max_frames were shown.
  bool step();
  FrontEndResult result() const;

  DriveSession& session() { return panel_->session(); }
  // The operator window's state and actions (what its widgets call).
  OperatorPanel& panel() { return *panel_; }
  // Where the operator window last drew a widget (window pixels), by its
  // label ("Stop", "Start", "Reset to start", "EY", ...): for tests that
  // click it. Empty rectangle when it was not drawn.
  SDL_Rect widget_rect(const std::string& label) const;
  // The dome window's pixels as they are now (BGR, read back from SDL).
  cv::Mat screenshot() const;
  Uint32 dome_window_id() const;
  Uint32 operator_window_id() const;
  bool running() const { return panel_->running(); }  // false while stopped from the operator window

 private:
  void draw_operator();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<OperatorPanel> panel_;
};

// Runs the front end until it is closed (or max_frames); writes the
// screenshot if asked.
FrontEndResult run_front_end(const DriveOptions& drive, const FrontEndOptions& options, std::ostream* notes);

}  // namespace dome::drive
