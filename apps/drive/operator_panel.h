#pragma once
// The operator window's state and actions (issue 9), apart from Dear ImGui:
// the ImGui code (sdl_front_end.cpp) only draws widgets and calls these, so
// tests drive the very same actions without a window. Actions never throw:
// what went wrong (a bad profile, no joystick, exact mode without a lens) is
// put in status() for the window to show, and nothing changes.
//
// To add a control: add an action here (and a test in
// tests/apps/drive_operator_panel_test.cpp), then a widget that calls it.

#include <memory>
#include <string>

#include "apps/drive/drive_session.h"

namespace dome::drive {

class OperatorPanel {
 public:
  // Builds the session (throws what DriveSession throws: bad input at start
  // is the caller's to report).
  OperatorPanel(const DriveOptions& drive, std::string profile_path, bool joystick_connected);

  DriveSession& session() { return *session_; }
  const DriveSession& session() const { return *session_; }
  // The options a rebuilt session uses (world, control, display, settings).
  const DriveOptions& drive() const { return drive_; }
  const std::string& status() const { return status_; }

  // Start / Stop: while stopped, the front end renders but does not advance.
  bool running() const { return running_; }
  void start() { running_ = true; }
  void stop() { running_ = false; }
  // Back to the start to repeat a test.
  void reset() { session_->reset(); }

  void choose_world(const std::string& name);  // a new session on that world's default start
  void choose_start(const std::string& name);
  void choose_control(ControlMode mode);  // joystick only when one is connected
  void choose_display(DisplayMode mode);  // exact only with a lens
  // Live EY, EZ, LY, LZ (rebuilds the warp table) and eye height.
  void set_settings(const SweetSpotSettings& settings);
  void set_eye_height(double metres);

  // The subject profile (optimise/subject_profile.h) at `path`.
  std::string profile_path;
  void load_profile();  // eye height and settings; refused for another frame size
  void save_profile();  // current settings, eye height and frame; other fields kept

 private:
  // Runs `change`, which returns the status to show ("" clears it); on an
  // error the status is the error and, when given, the options are put back.
  template <class F>
  void attempt(F&& change, const DriveOptions* restore = nullptr);

  void rebuild();
  DriveOptions drive_;
  bool joystick_ = false;
  std::unique_ptr<DriveSession> session_;
  bool running_ = true;
  std::string status_;
};

}  // namespace dome::drive
