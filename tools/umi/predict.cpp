// Simulate before send on the MuJoCo plant (see predict.hpp).
#include "tools/umi/predict.hpp"

#include <filesystem>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include "core/uplink/messages.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "tools/umi/predict_out.hpp"

namespace gcmsc::umi {
namespace {

bool makeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return std::filesystem::is_directory(dir, ec);
}

std::string quoteForGnuplot(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '\'' ? '"' : c);
  return o;
}

/// predict.png: force in FORCE (top) and the accommodation's translation trDel (bottom)
/// against sequence time, step boundaries marked. False if gnuplot failed.
bool plot(const std::string& csv, const std::string& png, const std::string& title,
          const std::vector<double>& boundaries) {
  std::string arrows;
  for (double t : boundaries)
    arrows += "set arrow from " + std::to_string(t) + ", graph 0 to " + std::to_string(t) +
              ", graph 1 nohead dt 3 lc rgb 'gray40'; ";
  const std::string script =
      "set terminal pngcairo noenhanced size 1000,760 font 'DejaVu Sans,10'; set output '" +
      quoteForGnuplot(png) +
      "'; set datafile separator ','; set grid; set key top left box opaque; "
      "set multiplot layout 2,1 title 'predicted: " +
      quoteForGnuplot(title) + " (gcmsc-umi simulate, MuJoCo plant)'; " + arrows +
      "set ylabel 'contact force in FORCE (N)'; "
      "plot '" +
      quoteForGnuplot(csv) +
      "' every ::1 using 1:4 with lines lw 2 title 'Fx', '' every ::1 using 1:5 with lines lw 2 "
      "title 'Fy', '' every ::1 using 1:6 with lines lw 2 title 'Fz'; " +
      arrows +
      "set xlabel 'sequence time (s)'; set ylabel 'trDel translation (mm)'; "
      "plot '" +
      quoteForGnuplot(csv) +
      "' every ::1 using 1:7 with lines lw 2 title 'x', '' every ::1 using 1:8 with lines lw 2 "
      "title 'y', '' every ::1 using 1:9 with lines lw 2 title 'z'; unset multiplot";
  const std::string cmd = "gnuplot -e \"" + script + "\" 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return false;
  char line[512];
  while (std::fgets(line, sizeof line, p)) std::fputs(line, stderr);
  return ::pclose(p) == 0;
}

/// The world file, if every step of seq fits it (step k a task of the env live for primitive k);
/// errors on stderr.
std::optional<sim::World> loadWorldFor(const Sequence& seq, const std::string& file) {
  auto w = sim::loadWorld(file);
  if (!w.ok()) {
    std::fprintf(stderr, "%sgcmsc-umi: --world: invalid world file\n", w.errorText().c_str());
    return std::nullopt;
  }
  // Gripper steps are not primitives: the world's parts count primitives only.
  std::size_t k = 0;
  for (std::size_t i = 0; i < seq.steps.size(); ++i) {
    if (seq.steps[i].is_gripper) continue;
    if (seq.steps[i].scene.env != w.world->envAt(k)) {
      std::fprintf(stderr,
                   "gcmsc-umi: step %zu (%s) is a task of env '%s', but the world (%s) has scene "
                   "'%s' live for primitive %zu: the sequence does not fit this remote's world\n",
                   i + 1, seq.steps[i].label.c_str(), seq.steps[i].scene.env.c_str(), file.c_str(),
                   w.world->envAt(k).c_str(), k + 1);
      return std::nullopt;
    }
    ++k;
  }
  return std::move(w.world);
}

/// The remote's world for seq: the world file's (each step runs in its part's scene), or the
/// one-scene world of the scene file or of the first step's task file (as gcmsc-sim SCENE.toml
/// --remote: the hand controller rests). Errors on stderr.
std::optional<sim::World> worldFor(const Sequence& seq, const PredictOptions& opt) {
  if (!opt.world_file.empty()) return loadWorldFor(seq, opt.world_file);
  std::optional<sim::SimTask> scene;
  if (!opt.scene_file.empty()) {
    const auto r = taskfile::loadFile(opt.scene_file);
    if (!r.ok()) {
      std::fprintf(stderr, "%sgcmsc-umi simulate: --scene: invalid task file\n",
                   r.errorText().c_str());
      return std::nullopt;
    }
    scene = sim::simTaskOf(r);
  } else {
    const Step* first = nullptr;
    for (const Step& s : seq.steps)
      if (!first && !s.is_gripper) first = &s;
    if (!first) {
      std::fprintf(stderr,
                   "gcmsc-umi simulate: only gripper steps: give the remote's scene (--scene or "
                   "--world)\n");
      return std::nullopt;
    }
    scene = sim::SimTask{first->task, first->scene};
  }
  // A remote site started with SCENE.toml has one scene: every step must be a task of it.
  for (std::size_t i = 0; i < seq.steps.size(); ++i) {
    if (seq.steps[i].is_gripper) continue;
    if (seq.steps[i].scene.env != scene->scene.env) {
      std::fprintf(stderr,
                   "gcmsc-umi simulate: step %zu (%s) is a task of env '%s', the scene is '%s' "
                   "(%s): one remote site has one scene unless it runs a world description "
                   "(--world, host_sim/envs/worlds.md)\n",
                   i + 1, seq.steps[i].label.c_str(), seq.steps[i].scene.env.c_str(),
                   scene->scene.env.c_str(), scene->scene.file.c_str());
      return std::nullopt;
    }
  }
  // The commands carry no script; worldOfScene has none.
  return sim::worldOfScene(*scene);
}

/// What the prediction runs on (printed before the scene is built).
void printPlant(const sim::World& world, const PredictOptions& opt) {
  const taskfile::Scene& first = world.parts.front().scene->scene;
  if (opt.world_file.empty()) {
    std::printf("predict: scene '%s' from %s, MuJoCo plant, %s path\n", first.env.c_str(),
                first.file.c_str(), opt.direct ? "direct" : "CAN");
  } else {
    std::printf("predict: world '%s' from %s, %zu parts, MuJoCo plant, %s path\n%s",
                world.name.c_str(), world.file.c_str(), world.parts.size(),
                opt.direct ? "direct" : "CAN", world.describe().c_str());
  }
}

/// How a step ended for the sequence.
enum class StepEnd { kNext, kStop, kFail };

/// Runs step i (0-based) on the runner, its Cartesian cycles to f (times since t0); prints its
/// prediction. kStop: the remote would flush the rest; kFail: the plant diverged or a scene
/// could not be built.
/// kNext, or (saying so) kStop when step i's result is not accepted.
StepEnd acceptedEnd(bool accepted, std::size_t i) {
  if (accepted) return StepEnd::kNext;
  std::printf(
      "predict: step %zu's result is not accepted: the remote would flush the rest and hold\n",
      i + 1);
  return StepEnd::kStop;
}

/// A gripper step: the executive's gripper command on the live scene's CAN gripper, as the
/// remote runs it (host_sim/sim/remote.cpp), until it ends; kStop when its result is not
/// accepted or the scene has no gripper.
StepEnd predictGripper(sim::WorldRunner& runner, const Step& s, std::size_t i, StepOutcome& out) {
  out.ran = true;
  sim::SimRunner& r = runner.runner();
  if (!r.gripperFitted()) {
    std::printf(
        "predict %zu %s: refused (no_gripper: the scene has no CAN gripper); the rest "
        "would be flushed\n",
        i + 1, s.label.c_str());
    out.result = "refused (no_gripper)";
    return StepEnd::kStop;
  }
  if (const board::GripperRequestError e = r.startGripper(sim::gripperRequestOf(s.grip));
      e != board::GripperRequestError::kOk) {
    std::printf("predict %zu %s: refused (%s)\n", i + 1, s.label.c_str(), board::toString(e));
    out.result = std::string("refused (") + board::toString(e) + ")";
    return StepEnd::kStop;
  }
  while (r.gripper().running() && !runner.faulted()) (void)runner.tick();
  if (runner.faulted()) {
    std::printf("predict %zu %s: %s\n", i + 1, s.label.c_str(), runner.faultText().c_str());
    out.result = "sim_diverged";
    return StepEnd::kFail;
  }
  const board::GripperCommand& g = r.gripper();
  out.result = board::toString(g.result());
  out.time_s = g.elapsed();
  out.peak_force_n = g.finalForce();
  std::printf("predict %zu %s: gripper %s after %.2f s, width %.1f mm, force %.1f N\n", i + 1,
              s.label.c_str(), board::toString(g.result()), g.elapsed(), 1e3 * g.finalWidth(),
              g.finalForce());
  out.accepted =
      (s.grip.accept_mask & uplink::gripperResultBit(sim::gripperResultCodeOf(g.result()))) != 0;
  return acceptedEnd(out.accepted, i);
}

StepEnd predictStep(sim::WorldRunner& runner, const Step& s, std::size_t i, double t0,
                    PredictFiles& files, StepOutcome& out) {
  if (s.is_gripper) return predictGripper(runner, s, i, out);
  out.ran = true;
  const ValidationError e = runner.start(s.task.params);
  if (!runner.lastChange().empty()) std::printf("predict: world %s\n", runner.lastChange().c_str());
  if (runner.faulted()) {
    std::printf("predict %zu %s: %s\n", i + 1, s.label.c_str(), runner.faultText().c_str());
    out.result = "scene_failed";
    return StepEnd::kFail;
  }
  if (!e.ok()) {
    std::printf("predict %zu %s: start refused (%s: %s); the rest would be flushed\n", i + 1,
                s.label.c_str(), toString(e.field), toString(e.reason));
    out.result = std::string("refused (") + toString(e.field) + ": " + toString(e.reason) + ")";
    return StepEnd::kStop;
  }
  while (runner.running()) {
    if (!runner.tick() || !runner.running()) continue;
    const GcmscStatus& st = runner.status();
    out.peak_force_n = std::max(out.peak_force_n, st.contact_force.head<3>().norm());
    files.cycle(runner.time() - t0, i, st, runner.progress().env_final);
  }
  if (runner.faulted()) {
    std::printf(
        "predict %zu %s: the simulation diverged (%s)\n", i + 1, s.label.c_str(),
        runner.faultText().empty() ? runner.finish().error.c_str() : runner.faultText().c_str());
    out.result = "sim_diverged";
    return StepEnd::kFail;
  }
  const GcmscStatus& st = runner.status();
  std::printf("predict %zu %s: %s after %.2f s (%u cycles), env %.3f %s\n", i + 1, s.label.c_str(),
              toString(st.result), st.time, unsigned(st.cycle), runner.progress().env_final,
              runner.progress().env_unit.c_str());
  out.result = toString(st.result);
  out.time_s = st.time;
  out.env = runner.progress().env_final;
  out.accepted = (s.accept_mask & uplink::resultBit(st.result)) != 0;
  return acceptedEnd(out.accepted, i);
}

}  // namespace

std::optional<sim::World> predictionWorld(const Sequence& seq, const PredictOptions& opt) {
  return worldFor(seq, opt);
}

int checkWorld(const Sequence& seq, const std::string& world_file) {
  const auto w = loadWorldFor(seq, world_file);
  if (!w) return 2;
  std::printf("world '%s' (%s):\n%s", w->name.c_str(), world_file.c_str(), w->describe().c_str());
  std::printf("ok: every step fits the scene the world has live for it\n");
  return 0;
}

int simulateMujoco(const Sequence& seq, const PredictOptions& opt,
                   std::vector<StepOutcome>* outcomes) {
  PredictFiles files;
  int rc = 0;
  const std::unique_ptr<sim::WorldRunner> prepared = preparePrediction(seq, opt, files, &rc);
  if (!prepared) return rc;
  sim::WorldRunner& runner = *prepared;
  const double t0 = runner.time();
  int exit_code = 0;
  std::vector<StepOutcome> local(seq.steps.size());
  std::vector<StepOutcome>& outs = outcomes ? *outcomes : local;
  outs.assign(seq.steps.size(), StepOutcome{});
  for (std::size_t i = 0; i < seq.steps.size(); ++i) outs[i].label = seq.steps[i].label;
  for (std::size_t i = 0; i < seq.steps.size(); ++i) {
    if (i > 0) files.boundary(runner.time() - t0);
    const StepEnd end = predictStep(runner, seq.steps[i], i, t0, files, outs[i]);
    if (end == StepEnd::kFail) return 4;
    if (end == StepEnd::kStop) {
      exit_code = 1;
      break;
    }
  }
  files.finish();
  return exit_code;
}

std::unique_ptr<sim::WorldRunner> preparePrediction(const Sequence& seq, const PredictOptions& opt,
                                                    PredictFiles& files, int* rc) {
  *rc = 2;
  if (seq.steps.empty()) {
    std::fprintf(stderr, "gcmsc-umi simulate: the sequence has no steps\n");
    return nullptr;
  }
  std::optional<sim::World> world = worldFor(seq, opt);
  if (!world) return nullptr;
  if (opt.edit_world) opt.edit_world(*world);
  if (!files.open(seq, opt)) return nullptr;
  sim::RunOptions ro;
  ro.direct = opt.direct;
  ro.max_sim_time_s = 1e12;  // the primitives' own time limits end them
  ro.ft = opt.ft;
  ro.noise_seed = opt.noise_seed;
  ro.arm = opt.arm;
  auto runner = std::make_unique<sim::WorldRunner>(*world, ro);
  printPlant(*world, opt);
  if (!runner->setup()) {
    std::printf("predict: the scene cannot be built: %s (%s)\n", runner->progress().result.c_str(),
                runner->progress().error.c_str());
    *rc = 4;
    return nullptr;
  }
  *rc = 0;
  return runner;
}

bool PredictFiles::open(const Sequence& seq, const PredictOptions& opt) {
  if (!opt.write_csv) return true;
  const std::string out = opt.out_dir.empty() ? seq.name + "-predict" : opt.out_dir;
  if (!makeDirs(out)) {
    std::fprintf(stderr, "gcmsc-umi simulate: cannot create %s\n", out.c_str());
    return false;
  }
  name_ = seq.name;
  csv_ = out + "/predict.csv";
  png_ = out + "/predict.png";
  plot_ = opt.plot;
  f_.open(csv_);
  if (!f_) {
    std::fprintf(stderr, "gcmsc-umi simulate: cannot write %s\n", csv_.c_str());
    return false;
  }
  f_ << "t,step,cycle,fx,fy,fz,trdel_x,trdel_y,trdel_z,env\n";
  return true;
}

void PredictFiles::cycle(double t, std::size_t i, const GcmscStatus& st, double env) {
  if (!f_.is_open()) return;
  char line[256];
  std::snprintf(line, sizeof line, "%.4f,%zu,%u,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", t, i + 1,
                unsigned(st.cycle), st.contact_force(0), st.contact_force(1), st.contact_force(2),
                st.trDel.translation().x() * 1e3, st.trDel.translation().y() * 1e3,
                st.trDel.translation().z() * 1e3, env);
  f_ << line;
}

void PredictFiles::finish() {
  if (!f_.is_open()) return;
  f_.close();
  std::printf("predict: per-cycle force and translation in %s\n", csv_.c_str());
  if (!plot_) return;
  if (plot(csv_, png_, name_, boundaries_))
    std::printf("predict: plot %s\n", png_.c_str());
  else
    std::printf("predict: gnuplot failed; no plot (the predictions above stand)\n");
}

}  // namespace gcmsc::umi
