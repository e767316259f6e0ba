// The live operator's input: maps, the SDL device (or virtual joystick) and the terminal keys.
#include "host_sim/live/input.hpp"

#include <termios.h>

#include <SDL2/SDL.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#if defined(__SANITIZE_ADDRESS__)
// In the ASan build (SAN=1): SDL's joystick subsystem asks D-Bus for devices, and libdbus keeps
// a buffer it never frees; LeakSanitizer leaves out blocks libdbus allocated, nothing else.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libdbus-1.so\n";
}
#endif

namespace gcmsc::live {

namespace {

const char* const kDofNames[6] = {"x", "y", "z", "rx", "ry", "rz"};

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == c) {
      out.push_back(cur);
      cur.clear();
    } else if (ch != ' ') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

/// "a3" / "b10" -> term (sign set by the caller). False when malformed.
bool parseSource(const std::string& s, MapTerm& t) {
  if (s.size() < 2 || (s[0] != 'a' && s[0] != 'b')) return false;
  char* end = nullptr;
  const long i = std::strtol(s.c_str() + 1, &end, 10);
  if (*end != '\0' || i < 0 || i > 63) return false;
  t.button = s[0] == 'b';
  t.index = static_cast<int>(i);
  return true;
}

/// "a0-a4+b2" -> terms.
bool parseTerms(const std::string& expr, std::vector<MapTerm>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < expr.size()) {
    double sign = 1.0;
    if (expr[i] == '+' || expr[i] == '-') {
      sign = expr[i] == '-' ? -1.0 : 1.0;
      ++i;
    }
    std::size_t j = i;
    while (j < expr.size() && expr[j] != '+' && expr[j] != '-') ++j;
    MapTerm t;
    if (!parseSource(expr.substr(i, j - i), t)) return false;
    t.sign = sign;
    out.push_back(t);
    i = j;
  }
  return !out.empty();
}

std::atomic<bool> g_quit{false};
void onSignal(int) {
  g_quit = true;
}

double applyDeadband(double v, double db) {
  const double a = std::abs(v);
  if (a <= db) return 0.0;
  return std::clamp(std::copysign((a - db) / (1.0 - db), v), -1.0, 1.0);
}

}  // namespace

bool parseAxisMap(const std::string& text, DeviceMap& m, std::string* error) {
  for (auto& d : m.dof) d.clear();
  for (const std::string& item : split(text, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    int dof = -1;
    for (int i = 0; i < 6; ++i)
      if (eq != std::string::npos && item.substr(0, eq) == kDofNames[i]) dof = i;
    if (dof < 0 || !parseTerms(item.substr(eq + 1), m.dof[dof])) {
      if (error)
        *error = "--live-axes: '" + item +
                 "': want DOF=TERMS, DOF one of x y z rx ry rz, "
                 "TERMS like a0, -a1, a5-a4, b10-b9";
      return false;
    }
  }
  return true;
}

bool parseButtonMap(const std::string& text, DeviceMap& m, std::string* error) {
  for (const std::string& item : split(text, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string k = eq == std::string::npos ? item : item.substr(0, eq);
    const std::string v = eq == std::string::npos ? "" : item.substr(eq + 1);
    int* slot = k == "deadman" ? &m.deadman
                : k == "end"   ? &m.end
                : k == "stop"  ? &m.stop
                : k == "abort" ? &m.abort
                               : nullptr;
    MapTerm t;
    if (slot && v == "none") {
      *slot = -1;
    } else if (slot && parseSource(v, t) && t.button) {
      *slot = t.index;
    } else {
      if (error) *error = "--live-buttons: '" + item + "': want deadman|end|stop|abort=bN or =none";
      return false;
    }
  }
  return true;
}

DeviceMap defaultGamepadMap() {
  DeviceMap m;
  // SDL_GameControllerAxis: 0 left x, 1 left y, 2 right x, 3 right y, 4/5 left/right trigger;
  // SDL_GameControllerButton: 0 A, 1 B, 2 X, 4 back, 6 start, 9/10 left/right shoulder.
  (void)parseAxisMap("x=a0,y=-a1,z=-a3,rx=a5-a4,ry=b10-b2,rz=a2", m, nullptr);
  (void)parseButtonMap("deadman=b9,end=b6,stop=b1,abort=b4", m, nullptr);
  return m;
}

DeviceMap defaultJoystickMap() {
  DeviceMap m;
  (void)parseAxisMap("x=a0,y=a1,z=a2,rx=a3,ry=a4,rz=a5", m, nullptr);
  (void)parseButtonMap("deadman=b0,end=b1,stop=b2,abort=b3", m, nullptr);
  return m;
}

bool parseVirtualScript(const std::string& text, std::vector<VirtualStep>& out,
                        std::string* error) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  out.clear();
  while (std::getline(in, line)) {
    ++n;
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::string tok;
    if (!(ls >> tok)) continue;
    VirtualStep s;
    char* end = nullptr;
    s.t_s = std::strtod(tok.c_str(), &end);
    bool ok = *end == '\0' && std::isfinite(s.t_s) && (out.empty() || s.t_s >= out.back().t_s);
    while (ok && ls >> tok) {
      MapTerm t;
      const auto eq = tok.find('=');
      ok = eq != std::string::npos && parseSource(tok.substr(0, eq), t);
      if (!ok) break;
      const double v = std::strtod(tok.c_str() + eq + 1, &end);
      ok = *end == '\0' && v >= -1.0 && v <= 1.0;
      if (!ok) break;
      if (t.button)
        s.buttons.emplace_back(t.index, v != 0.0);
      else
        s.axes.emplace_back(t.index, v);
    }
    if (!ok) {
      if (error)
        *error = "virtual script line " + std::to_string(n) +
                 ": want 'T a<N>=V b<N>=0|1', T ascending, V in -1..1";
      return false;
    }
    out.push_back(s);
  }
  return true;
}

namespace {

/// The terminal's keys (stdin in non-canonical mode, no echo; restored on destruction). Raw
/// key presses have no release events, so keys latch: each press steps a DOF's deflection by
/// 0.25, space zeroes all six, Tab toggles the deadman (the clutch).
class TerminalKeys {
 public:
  bool open() {
    if (tcgetattr(0, &saved_) != 0) return false;  // not a terminal
    termios t = saved_;
    t.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(0, TCSANOW, &t) != 0) return false;
    std::setvbuf(stdin, nullptr, _IONBF, 0);
    open_ = true;
    return true;
  }
  ~TerminalKeys() {
    if (open_) (void)tcsetattr(0, TCSANOW, &saved_);
  }
  [[nodiscard]] bool isOpen() const { return open_; }
  /// Reads the keys pressed since the last call; true once a key (any) was pressed.
  void poll(OperatorSample& s) {
    if (!open_) return;
    for (int n = 0; n < 64; ++n) {
      const int c = std::fgetc(stdin);
      if (c == EOF) {
        std::clearerr(stdin);
        break;
      }
      key(c);
    }
    for (int i = 0; i < 6; ++i) s.deflection(i) = latched_(i);
    s.engaged = engaged_;
    s.end = s.end || end_;
    s.stop = s.stop || stop_;
    s.abort = s.abort || abort_;
    end_ = stop_ = abort_ = false;
  }

 private:
  void key(int c) {
    static const char kPlus[] = "dwrile", kMinus[] = "asfkjq";
    for (int i = 0; i < 6; ++i) {
      if (c == kPlus[i]) latched_(i) = std::min(1.0, latched_(i) + 0.25);
      if (c == kMinus[i]) latched_(i) = std::max(-1.0, latched_(i) - 0.25);
    }
    if (c == ' ') latched_.setZero();
    if (c == '\t') engaged_ = !engaged_;
    if (c == '\n' || c == '\r') end_ = true;
    if (c == 'x') stop_ = true;
    if (c == 'X') abort_ = true;
  }
  termios saved_{};
  bool open_ = false;
  Vec6 latched_ = Vec6::Zero();
  bool engaged_ = false, end_ = false, stop_ = false, abort_ = false;
};

class SdlInput final : public OperatorInput {
 public:
  ~SdlInput() override {
    if (pad_) SDL_GameControllerClose(pad_);
    if (js_ && !pad_) SDL_JoystickClose(js_);
    if (virtual_index_ >= 0) (void)SDL_JoystickDetachVirtual(virtual_index_);
    if (sdl_) SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
  }

  bool open(const InputOptions& o, std::string* error) {
    deadband_ = o.deadband;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    if (!o.virtual_script.empty() && !loadScript(o.virtual_script, error)) return false;
    // No window: joystick and game-controller events need no video driver.
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    if (SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0) {
      *error = std::string("SDL: ") + SDL_GetError();
      return false;
    }
    sdl_ = true;
    int index = o.device_index;
    if (!script_.empty() && !attachVirtual(index, error)) return false;
    if (index < SDL_NumJoysticks()) openDevice(index);
    if (o.keyboard) (void)keys_.open();
    if (!js_ && !keys_.isOpen()) {
      *error = "no input: no joystick or game controller found (SDL index " +
               std::to_string(o.device_index) +
               "), stdin is not a terminal for the keys, no --live-virtual script";
      return false;
    }
    if (js_) {
      map_ = pad_ ? defaultGamepadMap() : defaultJoystickMap();
      if (!o.axis_map.empty() && !parseAxisMap(o.axis_map, map_, error)) return false;
      if (!o.button_map.empty() && !parseButtonMap(o.button_map, map_, error)) return false;
    }
    return true;
  }

  std::string description() const override {
    std::string d;
    if (pad_)
      d = std::string("SDL game controller '") + SDL_GameControllerName(pad_) + "'";
    else if (js_)
      d = std::string("SDL joystick '") + SDL_JoystickName(js_) + "' (" +
          std::to_string(SDL_JoystickNumAxes(js_)) + " axes, " +
          std::to_string(SDL_JoystickNumButtons(js_)) + " buttons)";
    if (keys_.isOpen()) d += std::string(d.empty() ? "" : " + ") + "terminal keys";
    return d;
  }

  OperatorSample sample(double t) override {
    OperatorSample s;
    if (js_) {
      playScript(t);
      SDL_JoystickUpdate();
      if (pad_) SDL_GameControllerUpdate();
      readDevice(s);
    }
    if (keys_.isOpen() && !js_)
      keys_.poll(s);  // the keys drive the grip only without a device
    else if (keys_.isOpen())
      pollControlKeys(s);
    s.quit = g_quit.load();
    if (!s.engaged) s.deflection.setZero();
    return s;
  }

  bool rumble(double strength) override {
    if (!js_) return false;
    const double k = std::clamp(strength, 0.0, 1.0);
    const auto v = static_cast<Uint16>(std::lround(k * 65535.0));
    const int rc =
        pad_ ? SDL_GameControllerRumble(pad_, v, v, 200) : SDL_JoystickRumble(js_, v, v, 200);
    if (rc != 0) return false;
    ++rumble_count_;
    rumble_max_ = std::max(rumble_max_, k);
    return true;
  }
  int rumbleCount() const override { return rumble_count_; }
  double rumbleMax() const override { return rumble_max_; }

 private:
  bool loadScript(const std::string& path, std::string* error) {
    std::FILE* f = std::fopen(path.c_str(), "r");
    if (!f) {
      *error = "--live-virtual: cannot read " + path;
      return false;
    }
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
    if (!parseVirtualScript(text, script_, error)) {
      *error = "--live-virtual " + path + ": " + *error;
      return false;
    }
    return true;
  }

  // A 6-axis joystick like a 3D mouse, four buttons (deadman, end, stop, abort), with a rumble
  // the device answers (so that the force-reflection cue is exercised without hardware).
  bool attachVirtual(int& index, std::string* error) {
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = SDL_JOYSTICK_TYPE_UNKNOWN;
    d.naxes = 6;
    d.nbuttons = 4;
    d.name = "gcmsc virtual 6-axis";
    d.Rumble = [](void*, Uint16, Uint16) { return 0; };
    virtual_index_ = SDL_JoystickAttachVirtualEx(&d);
    if (virtual_index_ < 0) {
      *error = std::string("SDL virtual joystick: ") + SDL_GetError();
      return false;
    }
    index = virtual_index_;
    return true;
  }

  void openDevice(int index) {
    if (SDL_IsGameController(index)) {
      pad_ = SDL_GameControllerOpen(index);
      if (pad_) js_ = SDL_GameControllerGetJoystick(pad_);
    }
    if (!js_) js_ = SDL_JoystickOpen(index);
  }

  void playScript(double t) {
    while (next_ < script_.size() && script_[next_].t_s <= t + 1e-9) {
      for (const auto& [i, v] : script_[next_].axes)
        (void)SDL_JoystickSetVirtualAxis(js_, i, static_cast<Sint16>(std::lround(v * 32767.0)));
      for (const auto& [i, v] : script_[next_].buttons)
        (void)SDL_JoystickSetVirtualButton(js_, i, v ? SDL_PRESSED : SDL_RELEASED);
      ++next_;
    }
  }

  double axis(int i) const {
    const Sint16 v = pad_
                         ? SDL_GameControllerGetAxis(pad_, static_cast<SDL_GameControllerAxis>(i))
                         : (i < SDL_JoystickNumAxes(js_) ? SDL_JoystickGetAxis(js_, i) : Sint16{0});
    return std::clamp(static_cast<double>(v) / 32767.0, -1.0, 1.0);
  }
  bool button(int i) const {
    if (i < 0) return false;
    return pad_ ? SDL_GameControllerGetButton(pad_, static_cast<SDL_GameControllerButton>(i)) != 0
                : (i < SDL_JoystickNumButtons(js_) && SDL_JoystickGetButton(js_, i) != 0);
  }

  void readDevice(OperatorSample& s) const {
    for (int d = 0; d < 6; ++d) {
      double v = 0.0;
      for (const MapTerm& t : map_.dof[d])
        v += t.sign * (t.button ? (button(t.index) ? 1.0 : 0.0) : axis(t.index));
      s.deflection(d) = applyDeadband(std::clamp(v, -1.0, 1.0), deadband_);
    }
    s.engaged = map_.deadman < 0 || button(map_.deadman);
    s.end = button(map_.end);
    s.stop = button(map_.stop);
    s.abort = button(map_.abort);
  }

  // With a device, the keys give only end, stop and abort.
  void pollControlKeys(OperatorSample& s) {
    OperatorSample k;
    keys_.poll(k);
    s.end = s.end || k.end;
    s.stop = s.stop || k.stop;
    s.abort = s.abort || k.abort;
  }

  bool sdl_ = false;
  SDL_Joystick* js_ = nullptr;
  SDL_GameController* pad_ = nullptr;
  int virtual_index_ = -1;
  std::vector<VirtualStep> script_;
  std::size_t next_ = 0;
  DeviceMap map_;
  double deadband_ = 0.1;
  TerminalKeys keys_;
  int rumble_count_ = 0;
  double rumble_max_ = 0.0;
};

}  // namespace

std::unique_ptr<OperatorInput> OperatorInput::open(const InputOptions& o, std::string* error) {
  auto in = std::make_unique<SdlInput>();
  if (!in->open(o, error)) return nullptr;
  return in;
}

}  // namespace gcmsc::live
