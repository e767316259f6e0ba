#include "host_sim/view/sim_view.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "host_sim/view/view.hpp"

namespace gcmsc::view {

using Clock = std::chrono::steady_clock;

namespace {
// SIGINT / SIGTERM while the window is open: quit as the Q key does (the run ends with
// operator_stop, files and the screenshot are written).
volatile std::sig_atomic_t g_quit = 0;
void onSignal(int) {
  g_quit = 1;
}
}  // namespace

std::function<bool(const sim::SimRunner&)> statesObserver(
    std::shared_ptr<StatesWriter> w, std::string dir, std::string task, double fps,
    std::function<bool(const sim::SimRunner&)> next) {
  return [w, dir, task, fps, next](const sim::SimRunner& r) {
    if (!w->isOpen() && r.plant()) {
      std::string err;
      if (!w->open(dir, r.plant()->mjcf(), fps, &err)) {
        std::fprintf(stderr, "gcmsc-sim: %s\n", err.c_str());
        return next ? next(r) : true;
      }
    }
    if (w->due(r.time()) || !r.running()) w->sample(sampleState(r, task), !r.running());
    return next ? next(r) : true;
  };
}

bool writePpm(const std::string& path, const std::vector<unsigned char>& rgb, int w, int h) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", w, h);
  const bool ok = std::fwrite(rgb.data(), 1, rgb.size(), f) == rgb.size();
  return std::fclose(f) == 0 && ok;
}

namespace {

/// The observer of one viewed run: paces the simulation to the wall clock, draws at v.fps,
/// handles pause, single step, restart and quit.
struct Pacer {
  Pacer(View* vw, const ViewRun& vr, const std::string& n) : view(vw), v(vr), name(n) {}
  View* view = nullptr;
  const ViewRun& v;
  const std::string& name;
  bool quit = false, restart = false;
  bool stepping = false;
  std::uint32_t step_cycle = 0;
  Clock::time_point wall0, last_draw;
  double sim0 = -1.0;
  SceneState last;

  void handle(const ViewInput& in, const sim::SimRunner& r) {
    if (in.quit || g_quit) quit = true;
    if (in.restart) restart = true;
    if (in.step && in.paused) {
      stepping = true;
      step_cycle = r.status().cycle;
      view->setPaused(false);
    }
  }
  void resync(const sim::SimRunner& r) {
    wall0 = Clock::now();
    sim0 = r.time();
  }
  bool operator()(const sim::SimRunner& r) {
    if (sim0 < 0.0) resync(r);
    if (stepping && r.status().cycle != step_cycle) {
      stepping = false;
      view->setPaused(true);
    }
    const auto now = Clock::now();
    if (now - last_draw >= std::chrono::duration<double>(1.0 / v.fps) || !r.running()) {
      last = sampleState(r, name);
      handle(view->frame(last), r);
      last_draw = now;
    }
    while (view->paused() && !quit && !restart) {
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
      handle(view->frame(last), r);
      resync(r);
    }
    if (quit || restart) return false;
    // Ahead of the wall clock: wait (behind it, e.g. while drawing: run on at full speed).
    const double ahead =
        (r.time() - sim0) / v.speed - std::chrono::duration<double>(Clock::now() - wall0).count();
    if (ahead > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    return true;
  }
};

}  // namespace

sim::RunResult runViewed(const sim::SimTask& task, const sim::RunOptions& opt,
                         const std::string& name, const ViewRun& v, std::string* error) {
  std::unique_ptr<View> view;
  sim::RunResult rr;
  if (!View::available(error)) return rr;  // nothing run, no files written
  g_quit = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  for (;;) {
    Pacer p(view.get(), v, name);
    sim::RunOptions o = opt;
    const auto next = opt.observe;
    o.observe = [&](const sim::SimRunner& r) {
      if (!view) {
        ViewOptions vo;
        vo.width = v.width;
        vo.height = v.height;
        vo.title = "gcmsc-sim " + name;
        view = View::open(r.plant()->mjcf(), vo, error);
        if (!view) return false;
        p.view = view.get();
      }
      const bool go = p(r);
      return (next ? next(r) : true) && go;
    };
    rr = sim::runTask(task, o);
    if (!view) return rr;
    // The primitive has ended: show the result until the operator quits or restarts.
    while (!p.quit && !p.restart && !v.close_at_end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      const ViewInput in = view->frame(p.last);
      p.quit = in.quit || g_quit;
      p.restart = in.restart;
    }
    if (!v.screenshot.empty()) {
      int w = 0, h = 0;
      const auto rgb = view->screenshot(&w, &h);
      if (!writePpm(v.screenshot, rgb, w, h) && error) *error = "cannot write " + v.screenshot;
    }
    if (!p.restart) return rr;
    view->setPaused(false);
  }
}

}  // namespace gcmsc::view
