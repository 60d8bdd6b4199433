#include "apps/drive/operator_panel.h"

#include "optimise/subject_profile.h"
#include "projection/core/error.h"

namespace dome::drive {

OperatorPanel::OperatorPanel(const DriveOptions& drive, std::string path, bool joystick_connected)
    : profile_path(std::move(path)),
      drive_(drive),
      joystick_(joystick_connected),
      session_(std::make_unique<DriveSession>(drive)) {}

void OperatorPanel::rebuild() {
  // The old session stays when the new one cannot be built.
  session_ = std::make_unique<DriveSession>(drive_);
}

void OperatorPanel::choose_world(const std::string& name) {
  if (name == session_->world().name) return;
  const DriveOptions before = drive_;
  drive_.world = name;
  drive_.start.clear();
  try {
    rebuild();
    status_ = "world " + session_->world().name + " loaded";
  } catch (const std::exception& e) {
    drive_ = before;
    status_ = e.what();
  }
}

void OperatorPanel::choose_start(const std::string& name) {
  try {
    session_->set_start(name);
    drive_.start = name;
    status_.clear();
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

void OperatorPanel::choose_control(ControlMode mode) {
  if (mode == drive_.control) return;
  if (mode == ControlMode::kJoystick && !joystick_) {
    status_ = "no joystick connected; staying on the keyboard";
    return;
  }
  const DriveOptions before = drive_;
  drive_.control = mode;
  try {
    rebuild();
    status_.clear();
  } catch (const std::exception& e) {
    drive_ = before;
    status_ = e.what();
  }
}

void OperatorPanel::choose_display(DisplayMode mode) {
  try {
    session_->set_display(mode);
    drive_.display = mode;
    status_.clear();
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

void OperatorPanel::set_settings(const SweetSpotSettings& s) {
  try {
    session_->set_settings(s);
    drive_.settings = session_->options().settings;
    status_.clear();
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

void OperatorPanel::set_eye_height(double metres) {
  try {
    session_->set_eye_height(metres);
    drive_.eye_height_m = metres;
    status_.clear();
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

void OperatorPanel::load_profile() {
  try {
    const SubjectProfile p = read_subject_profile(profile_path);
    check_profile_frame(p, drive_.frame, profile_path);
    session_->apply_profile(p);
    drive_.settings = p.settings;
    drive_.eye_height_m = p.eye_level_m;
    status_ = "loaded " + profile_path;
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

void OperatorPanel::save_profile() {
  try {
    SubjectProfile p;
    p.name = "subject";
    try {
      p = read_subject_profile(profile_path);  // keep the fields we do not edit
    } catch (const InputError&) {
    }
    const SweetSpotSettings settings = session_->options().settings;
    const bool changed = !(settings.ey == p.settings.ey && settings.ez == p.settings.ez &&
                           settings.ly == p.settings.ly && settings.lz == p.settings.lz);
    // Fit figures describe the settings they were found for, not the operator's.
    if (changed || session_->options().eye_height_m != p.eye_level_m) p.fit.reset();
    p.settings = settings;
    p.eye_level_m = session_->options().eye_height_m;
    p.frame = drive_.frame;
    write_subject_profile(profile_path, p);
    status_ = "saved " + profile_path;
  } catch (const std::exception& e) {
    status_ = e.what();
  }
}

}  // namespace dome::drive
