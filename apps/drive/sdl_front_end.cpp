#include "apps/drive/sdl_front_end.h"

#include <imgui.h>
#include <imgui_impl_sdl.h>
#include <imgui_impl_sdlrenderer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "projection/atomic_file.h"
#include "projection/error.h"
#include "sim2d/world.h"

namespace dome::drive {

using sim::control::Command;

namespace {

// A short falling "clunk": 0.15 s of a 440 Hz tone with a fast decay,
// generated once (SDL audio, signed 16-bit mono at 44.1 kHz).
std::vector<int16_t> collision_sound() {
  constexpr int kRate = 44100;
  std::vector<int16_t> s(kRate * 15 / 100);
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    const double f = 440.0 * (1.0 - 0.4 * t / 0.15);
    s[i] = static_cast<int16_t>(12000.0 * std::exp(-t * 25.0) * std::sin(2 * M_PI * f * t));
  }
  return s;
}

std::optional<Command> key_command(SDL_Keycode k) {
  switch (k) {
    case SDLK_KP_8: case SDLK_UP: return Command::kForward;
    case SDLK_KP_2: case SDLK_DOWN: return Command::kReverse;
    case SDLK_KP_4: case SDLK_LEFT: return Command::kLeft;
    case SDLK_KP_6: case SDLK_RIGHT: return Command::kRight;
    case SDLK_KP_5: case SDLK_SPACE: return Command::kStop;
    default: return std::nullopt;
  }
}

}  // namespace

struct SdlFrontEnd::Impl {
  DriveOptions drive;
  FrontEndOptions opt;
  std::ostream* notes = nullptr;
  SDL_Window* dome_win = nullptr;
  SDL_Renderer* dome_ren = nullptr;
  SDL_Texture* tex = nullptr;
  SDL_Window* op_win = nullptr;
  SDL_Renderer* op_ren = nullptr;
  bool imgui = false;
  SDL_AudioDeviceID audio = 0;
  std::vector<int16_t> beep;
  SDL_GameController* pad = nullptr;
  SDL_Joystick* joy = nullptr;
  int frames = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  bool quit = false;
  size_t next_command = 0;
  cv::Mat shot;
  // Operator window state.
  char profile[512] = {0};
  float settings[4] = {0, 0, 0, 0};
  float eye = 1.2f;
  std::string status;

  void note(const std::string& line) const {
    if (notes) *notes << "dome drive: " << line << "\n";
  }
  ~Impl() {
    if (imgui) {
      ImGui_ImplSDLRenderer_Shutdown();
      ImGui_ImplSDL2_Shutdown();
      ImGui::DestroyContext();
    }
    if (pad) SDL_GameControllerClose(pad);
    if (joy) SDL_JoystickClose(joy);
    if (audio) SDL_CloseAudioDevice(audio);
    if (tex) SDL_DestroyTexture(tex);
    if (op_ren) SDL_DestroyRenderer(op_ren);
    if (op_win) SDL_DestroyWindow(op_win);
    if (dome_ren) SDL_DestroyRenderer(dome_ren);
    if (dome_win) SDL_DestroyWindow(dome_win);
    SDL_Quit();
  }
};

SdlFrontEnd::SdlFrontEnd(const DriveOptions& drive, const FrontEndOptions& options, std::ostream* notes)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.drive = drive;
  m.opt = options;
  m.notes = notes;
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0");
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_EVENTS) != 0) {
    const std::string why = SDL_GetError();
    SDL_Quit();
    throw InputError("", 0, "DISPLAY", "no display to open (" + why + "); run with --headless --out DIR");
  }
  const int displays = SDL_GetNumVideoDisplays();
  if (options.screen < 0 || options.screen >= displays)
    throw InputError("", 0, "--screen", "display " + std::to_string(options.screen) + " is not there (" +
                                            std::to_string(displays) + " connected); pick 0.." +
                                            std::to_string(std::max(0, displays - 1)));
  // Input devices.
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) == 0 && SDL_NumJoysticks() > 0) {
    if (SDL_IsGameController(0)) {
      m.pad = SDL_GameControllerOpen(0);
    } else {
      m.joy = SDL_JoystickOpen(0);
    }
  }
  if (m.drive.control == ControlMode::kJoystick && !m.pad && !m.joy) {
    m.note("no joystick connected; carrying on with the keyboard (keypad 8/4/6/2/5, arrows)");
    m.drive.control = ControlMode::kKeypad;
  }
  // Collision sound.
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) == 0) {
    SDL_AudioSpec want{}, have{};
    want.freq = 44100;
    want.format = AUDIO_S16SYS;
    want.channels = 1;
    want.samples = 1024;
    m.audio = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
    if (m.audio) {
      m.beep = collision_sound();
      SDL_PauseAudioDevice(m.audio, 0);
    }
  }
  if (!m.audio) m.note(std::string("no audio device (") + SDL_GetError() + "); collisions are silent");

  session_ = std::make_unique<DriveSession>(m.drive);
  const FrameGeometry& f = m.drive.frame;
  const Uint32 flags = SDL_WINDOW_SHOWN | (options.fullscreen ? SDL_WINDOW_FULLSCREEN : 0);
  m.dome_win = SDL_CreateWindow("dome", SDL_WINDOWPOS_CENTERED_DISPLAY(options.screen),
                                SDL_WINDOWPOS_CENTERED_DISPLAY(options.screen), f.width, f.height, flags);
  if (!m.dome_win) throw InputError("", 0, "--screen", std::string("cannot open the dome window: ") + SDL_GetError());
  m.dome_ren = SDL_CreateRenderer(m.dome_win, -1, SDL_RENDERER_ACCELERATED);
  if (!m.dome_ren) m.dome_ren = SDL_CreateRenderer(m.dome_win, -1, SDL_RENDERER_SOFTWARE);
  if (!m.dome_ren) throw std::runtime_error(std::string("SDL renderer: ") + SDL_GetError());
  SDL_RenderSetLogicalSize(m.dome_ren, f.width, f.height);  // full screen on another mode: scaled, letterboxed
  m.tex = SDL_CreateTexture(m.dome_ren, SDL_PIXELFORMAT_BGR24, SDL_TEXTUREACCESS_STREAMING, f.width, f.height);
  if (!m.tex) throw std::runtime_error(std::string("SDL texture: ") + SDL_GetError());

  if (options.operator_window) {
    m.op_win = SDL_CreateWindow("dome operator", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, 900, 720,
                                SDL_WINDOW_SHOWN | SDL_WINDOW_RESIZABLE);
    if (m.op_win) m.op_ren = SDL_CreateRenderer(m.op_win, -1, SDL_RENDERER_SOFTWARE);
    if (!m.op_ren) {
      m.note(std::string("cannot open the operator window (") + SDL_GetError() + "); carrying on without it");
    } else {
      IMGUI_CHECKVERSION();
      ImGui::CreateContext();
      ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
      ImGui::StyleColorsDark();
      ImGui_ImplSDL2_InitForSDLRenderer(m.op_win);
      ImGui_ImplSDLRenderer_Init(m.op_ren);
      m.imgui = true;
    }
  }
  std::snprintf(m.profile, sizeof m.profile, "%s", options.profile_path.c_str());
  const auto& s = m.drive.settings;
  m.settings[0] = static_cast<float>(s.ey), m.settings[1] = static_cast<float>(s.ez);
  m.settings[2] = static_cast<float>(s.ly), m.settings[3] = static_cast<float>(s.lz);
  m.eye = static_cast<float>(m.drive.eye_height_m);
}

SdlFrontEnd::~SdlFrontEnd() {
  session_.reset();
  impl_.reset();
}

Uint32 SdlFrontEnd::dome_window_id() const { return SDL_GetWindowID(impl_->dome_win); }
Uint32 SdlFrontEnd::operator_window_id() const { return impl_->op_win ? SDL_GetWindowID(impl_->op_win) : 0; }

cv::Mat SdlFrontEnd::screenshot() const { return impl_->shot.clone(); }

FrontEndResult SdlFrontEnd::result() const {
  FrontEndResult r;
  r.frames = impl_->frames;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->start).count();
  r.fps = s > 0 ? impl_->frames / s : 0;
  r.collisions = session_->collisions();
  r.sim_s = session_->state().t;
  r.control = impl_->drive.control;
  return r;
}

void SdlFrontEnd::rebuild_session() {
  Impl& m = *impl_;
  try {
    auto next = std::make_unique<DriveSession>(m.drive);
    session_ = std::move(next);
    m.status = "world " + session_->world().name + " loaded";
  } catch (const std::exception& e) {
    m.status = e.what();
  }
}

// The operator window: world, start, control and display mode, subject
// profile, start/stop/reset, live settings, top-down map with trajectory.
void SdlFrontEnd::draw_operator() {
  Impl& m = *impl_;
  ImGui_ImplSDLRenderer_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
  ImGui::Begin("Operator", nullptr, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
  const auto& st = session_->state();
  ImGui::Text("t %.1f s   speed %.2f m/s   collisions %zu   %s   %.0f fps", st.t, st.v, session_->collisions(),
              sim::control::state_name(session_->fsm_state()), result().fps);

  static const char* kWorlds[] = {"hall", "track", "corridor"};
  int world = 0;
  for (int i = 0; i < 3; ++i)
    if (session_->world().name == kWorlds[i]) world = i;
  if (ImGui::Combo("world", &world, kWorlds, 3) && session_->world().name != kWorlds[world]) {
    m.drive.world = kWorlds[world];
    m.drive.start = "";
    rebuild_session();
  }
  const auto& starts = session_->world().starts;
  if (ImGui::BeginCombo("start", m.drive.start.empty() ? "(default)" : m.drive.start.c_str())) {
    for (const auto& s : starts)
      if (ImGui::Selectable(s.name.c_str(), s.name == m.drive.start)) {
        m.drive.start = s.name;
        session_->set_start(s.name);
      }
    ImGui::EndCombo();
  }
  int control = static_cast<int>(m.drive.control);
  ImGui::Text("control");
  ImGui::SameLine();
  bool changed = ImGui::RadioButton("keypad", &control, 0);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("joystick", &control, 1);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("tcp", &control, 2);
  if (changed && control != static_cast<int>(m.drive.control)) {
    if (control == 1 && !m.pad && !m.joy) {
      m.status = "no joystick connected; staying on the keyboard";
    } else {
      m.drive.control = static_cast<ControlMode>(control);
      rebuild_session();
    }
  }
  if (session_->tcp_port()) {
    ImGui::SameLine();
    ImGui::Text("port %d", session_->tcp_port());
  }
  int display = static_cast<int>(session_->options().display);
  ImGui::Text("display");
  ImGui::SameLine();
  bool dchanged = ImGui::RadioButton("dome", &display, 0);
  ImGui::SameLine();
  dchanged |= ImGui::RadioButton("perspective", &display, 1);
  if (session_->options().exact) {
    ImGui::SameLine();
    dchanged |= ImGui::RadioButton("exact", &display, 2);
  }
  if (dchanged && display != static_cast<int>(session_->options().display)) {
    try {
      session_->set_display(static_cast<DisplayMode>(display));
      m.drive.display = session_->options().display;
    } catch (const std::exception& e) {
      m.status = e.what();
    }
  }
  if (ImGui::Button(running_ ? "Stop" : "Start")) running_ = !running_;
  ImGui::SameLine();
  if (ImGui::Button("Reset to start")) session_->reset();

  ImGui::Separator();
  bool s_changed = false;
  s_changed |= ImGui::SliderFloat("EY", &m.settings[0], -0.95f, 0.95f, "%.2f");
  s_changed |= ImGui::SliderFloat("EZ", &m.settings[1], -0.95f, 0.95f, "%.2f");
  s_changed |= ImGui::SliderFloat("LY", &m.settings[2], -0.95f, 0.95f, "%.2f");
  s_changed |= ImGui::SliderFloat("LZ", &m.settings[3], -0.95f, 0.95f, "%.2f");
  if (s_changed) {
    try {
      session_->set_settings({m.settings[0], m.settings[1], m.settings[2], m.settings[3]});
      m.drive.settings = session_->options().settings;
      m.status.clear();
    } catch (const std::exception& e) {
      m.status = e.what();
    }
  }
  if (ImGui::SliderFloat("eye height m", &m.eye, 0.5f, 1.6f, "%.2f")) {
    session_->set_eye_height(m.eye);
    m.drive.eye_height_m = m.eye;
  }
  ImGui::InputText("profile", m.profile, sizeof m.profile);
  if (ImGui::Button("Load profile")) {
    try {
      const SubjectProfile p = read_subject_profile(m.profile);
      check_profile_frame(p, m.drive.frame, m.profile);
      session_->apply_profile(p);
      m.drive.settings = p.settings;
      m.drive.eye_height_m = p.eye_height_m;
      m.settings[0] = static_cast<float>(p.settings.ey), m.settings[1] = static_cast<float>(p.settings.ez);
      m.settings[2] = static_cast<float>(p.settings.ly), m.settings[3] = static_cast<float>(p.settings.lz);
      m.eye = static_cast<float>(p.eye_height_m);
      m.status = "loaded " + std::string(m.profile);
    } catch (const std::exception& e) {
      m.status = e.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Save to profile")) {
    try {
      SubjectProfile p;
      try {
        p = read_subject_profile(m.profile);  // keep the fields we do not edit
      } catch (const InputError&) {
      }
      p.settings = session_->options().settings;
      p.eye_height_m = session_->options().eye_height_m;
      p.frame = m.drive.frame;
      write_subject_profile(p, m.profile);
      m.status = "saved " + std::string(m.profile);
    } catch (const std::exception& e) {
      m.status = e.what();
    }
  }
  if (!m.status.empty()) ImGui::TextWrapped("%s", m.status.c_str());

  // Top-down map: walls, obstacles, trajectory, the chair.
  ImGui::Separator();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const sim::World& w = session_->world();
  const double sx = avail.x / (w.max.x - w.min.x), sy = avail.y / (w.max.y - w.min.y);
  const double k = std::max(1e-6, std::min(sx, sy));
  auto to_screen = [&](double x, double y) {
    return ImVec2(origin.x + static_cast<float>((x - w.min.x) * k),
                  origin.y + static_cast<float>((w.max.y - y) * k));  // north up
  };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(to_screen(w.min.x, w.max.y), to_screen(w.max.x, w.min.y), IM_COL32(30, 30, 34, 255));
  for (const auto& z : w.zones)
    for (size_t i = 0; i < z.polygon.size(); ++i) {
      const auto& a = z.polygon[i];
      const auto& b = z.polygon[(i + 1) % z.polygon.size()];
      dl->AddLine(to_screen(a.x, a.y), to_screen(b.x, b.y), IM_COL32(90, 110, 150, 255));
    }
  for (size_t i = 0; i + 1 < w.centre_line.size(); ++i)
    dl->AddLine(to_screen(w.centre_line[i].x, w.centre_line[i].y),
                to_screen(w.centre_line[i + 1].x, w.centre_line[i + 1].y), IM_COL32(200, 180, 40, 160));
  for (const auto& wall : w.walls)
    for (size_t i = 0; i + 1 < wall.points.size() + (wall.closed ? 1 : 0); ++i) {
      const auto& a = wall.points[i];
      const auto& b = wall.points[(i + 1) % wall.points.size()];
      dl->AddLine(to_screen(a.x, a.y), to_screen(b.x, b.y), IM_COL32(220, 220, 220, 255), 2.0f);
    }
  for (const auto& o : w.obstacles) {
    if (o.is_circle) {
      dl->AddCircleFilled(to_screen(o.centre.x, o.centre.y), std::max(2.0f, static_cast<float>(o.radius * k)),
                          IM_COL32(250, 110, 10, 255));
    } else {
      for (size_t i = 0; i < o.polygon.size(); ++i) {
        const auto& a = o.polygon[i];
        const auto& b = o.polygon[(i + 1) % o.polygon.size()];
        dl->AddLine(to_screen(a.x, a.y), to_screen(b.x, b.y), IM_COL32(120, 150, 190, 255), 2.0f);
      }
    }
  }
  const auto& tr = session_->trajectory();
  for (size_t i = 1; i < tr.size(); ++i)
    dl->AddLine(to_screen(tr[i - 1].x, tr[i - 1].y), to_screen(tr[i].x, tr[i].y), IM_COL32(60, 220, 90, 255), 1.5f);
  const auto& p = st.pose;
  const double c = std::cos(p.heading), s = std::sin(p.heading);
  dl->AddTriangleFilled(to_screen(p.x + 0.6 * c, p.y + 0.6 * s), to_screen(p.x - 0.3 * c - 0.3 * s, p.y - 0.3 * s + 0.3 * c),
                        to_screen(p.x - 0.3 * c + 0.3 * s, p.y - 0.3 * s - 0.3 * c), IM_COL32(255, 80, 80, 255));
  ImGui::End();
  ImGui::Render();
  SDL_SetRenderDrawColor(m.op_ren, 20, 20, 24, 255);
  SDL_RenderClear(m.op_ren);
  ImGui_ImplSDLRenderer_RenderDrawData(ImGui::GetDrawData());
  SDL_RenderPresent(m.op_ren);
}

bool SdlFrontEnd::step() {
  Impl& m = *impl_;
  SDL_Event e;
  while (SDL_PollEvent(&e)) {
    if (m.imgui) ImGui_ImplSDL2_ProcessEvent(&e);
    if (e.type == SDL_QUIT) m.quit = true;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE) m.quit = true;
    if (e.type == SDL_KEYDOWN && !e.key.repeat) {
      const bool typing = m.imgui && e.key.windowID == operator_window_id() && ImGui::GetIO().WantCaptureKeyboard;
      if (typing) continue;
      if (e.key.keysym.sym == SDLK_ESCAPE) m.quit = true;
      if (e.key.keysym.sym == SDLK_r) session_->reset();
      if (const auto c = key_command(e.key.keysym.sym)) session_->command(*c);
    }
  }
  if (m.quit) return false;
  while (m.next_command < m.opt.commands.size() && m.opt.commands[m.next_command].first <= session_->state().t + 1e-9)
    session_->command(m.opt.commands[m.next_command++].second);
  if (m.drive.control == ControlMode::kJoystick) {
    double x = 0, y = 0, throttle = 1;
    if (m.pad) {
      x = SDL_GameControllerGetAxis(m.pad, SDL_CONTROLLER_AXIS_LEFTX) / 32767.0;
      y = -SDL_GameControllerGetAxis(m.pad, SDL_CONTROLLER_AXIS_LEFTY) / 32767.0;
    } else if (m.joy) {
      x = SDL_JoystickGetAxis(m.joy, 0) / 32767.0;
      y = -SDL_JoystickGetAxis(m.joy, 1) / 32767.0;
      const int axes = SDL_JoystickNumAxes(m.joy);
      // A throttle lever (axis 2 of three, 3 of four or more): pushed
      // forward (-32768) is full speed.
      if (axes >= 3) throttle = (1.0 - SDL_JoystickGetAxis(m.joy, axes >= 4 ? 3 : 2) / 32767.0) / 2.0;
    }
    session_->set_joystick(x, y, throttle);
  }
  if (running_) {
    session_->advance(m.opt.frame_dt_s);
    if (session_->new_touches() > 0 && m.audio)
      SDL_QueueAudio(m.audio, m.beep.data(), static_cast<Uint32>(m.beep.size() * sizeof(int16_t)));
  }
  const cv::Mat& frame = session_->render();
  SDL_UpdateTexture(m.tex, nullptr, frame.data, static_cast<int>(frame.step));
  SDL_SetRenderDrawColor(m.dome_ren, 0, 0, 0, 255);
  SDL_RenderClear(m.dome_ren);
  SDL_RenderCopy(m.dome_ren, m.tex, nullptr, nullptr);
  if (m.opt.capture || !m.opt.screenshot.empty()) {
    // Read back before presenting: after SDL_RenderPresent the back
    // buffer's contents are undefined.
    m.shot.create(frame.rows, frame.cols, CV_8UC3);
    SDL_RenderReadPixels(m.dome_ren, nullptr, SDL_PIXELFORMAT_BGR24, m.shot.data, static_cast<int>(m.shot.step));
  }
  SDL_RenderPresent(m.dome_ren);
  if (m.imgui) draw_operator();
  ++m.frames;
  return !(m.opt.max_frames > 0 && m.frames >= m.opt.max_frames);
}

FrontEndResult run_front_end(const DriveOptions& drive, const FrontEndOptions& options, std::ostream* notes) {
  SdlFrontEnd fe(drive, options, notes);
  while (fe.step()) {
  }
  if (!options.screenshot.empty()) {
    AtomicFile file(options.screenshot);
    if (!cv::imwrite(file.temp_path(), fe.screenshot())) throw std::runtime_error("cannot write " + options.screenshot);
    file.commit();
  }
  return fe.result();
}

}  // namespace dome::drive
