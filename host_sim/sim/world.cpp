// World descriptions of the simulated remote site (see world.hpp).
#include "host_sim/sim/world.hpp"

#include <filesystem>
#include <set>
#include <utility>

#include <toml++/toml.h>

#include "host_sim/envs/envs.hpp"
#include "host_sim/taskfile/toml_errors.hpp"

namespace gcmsc::sim {
namespace fs = std::filesystem;

const WorldPart& World::part(std::size_t k) const {
  return parts[k < parts.size() ? k : parts.size() - 1];
}

const std::string& World::envAt(std::size_t k) const {
  if (k >= parts.size()) k = parts.size() - 1;
  for (std::size_t i = k + 1; i-- > 0;) {
    if (parts[i].scene) return parts[i].scene->scene.env;
  }
  return parts.front().scene->scene.env;  // parts[0] always has a scene
}

std::string World::describe() const {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const WorldPart& p = parts[i];
    s += "part " + std::to_string(i + 1) + " " + p.name + ": ";
    if (p.scene)
      s += "scene " + p.scene->scene.env + " (" + p.scene->scene.file +
           (i ? ", arm carried over)" : ")");
    else
      s += "scene " + envAt(i) + " goes on";
    s += ", gripper " + p.gripper;
    s += p.operator_file.empty() ? ", hand controller at rest"
                                 : ", operator script of " + p.operator_file;
    s += "\n";
  }
  s += "(primitives after part " + std::to_string(parts.size()) + " run as part " +
       std::to_string(parts.size()) + ")\n";
  return s;
}

std::string WorldLoad::errorText() const {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

namespace {

class WorldLoader : public taskfile::TomlFileErrors {
 public:
  explicit WorldLoader(std::string file) : TomlFileErrors(std::move(file)) {}
  std::optional<SimTask> task(const toml::node& at, const std::string& rel, const fs::path& dir,
                              const char* what) {
    fs::path p = rel;
    if (p.is_relative()) p = dir / p;
    const auto l = taskfile::loadFile(p.lexically_normal().string());
    if (!l.ok()) {
      std::string msg = l.errorText();
      while (!msg.empty() && msg.back() == '\n') msg.pop_back();
      error(at, std::string(what) + ": the task file is not valid:\n  " + msg);
      return std::nullopt;
    }
    return simTaskOf(l);
  }

  WorldLoad run() {
    WorldLoad res;
    toml::table root;
    if (!parse(root)) {
      res.errors = errors;
      return res;
    }
    checkKeys(root, {"world", "part"}, "world file");
    World w;
    w.file = file_;
    fs::path dir = fs::path(file_).parent_path();
    if (const auto* t = root.get_as<toml::table>("world")) {
      checkKeys(*t, {"name", "task_dir", "notes"}, "[world]");
      if (const auto* n = t->get_as<std::string>("name")) w.name = n->get();
      if (const auto* d = t->get_as<std::string>("task_dir")) {
        const fs::path dp = d->get();
        dir = dp.is_relative() ? dir / dp : dp;
      }
    } else {
      error("missing [world] table (name, task_dir)");
    }
    const auto* parts = root.get_as<toml::array>("part");
    if (!parts || parts->empty()) error("no [[part]] entries: a world has at least one scene");
    if (parts) {
      for (auto&& n : *parts) {
        WorldPart p;
        if (readPart(n, w.parts.size(), dir, p)) w.parts.push_back(std::move(p));
      }
    }
    res.errors = errors;
    if (errors.empty()) res.world = std::move(w);
    return res;
  }

 private:
  /// One [[part]] n, the k-th (0-based), into p; false (error reported) if it is not valid.
  bool readPart(const toml::node& n, std::size_t k, const fs::path& dir, WorldPart& p) {
    const auto* t = n.as_table();
    if (!t) {
      error(n, "[[part]] must be a table");
      return false;
    }
    if (!checkKeys(*t, {"name", "scene", "gripper", "operator", "notes"}, "part")) return false;
    const auto* nm = t->get_as<std::string>("name");
    p.name = nm ? nm->get() : "part " + std::to_string(k + 1);
    const std::string label = "part " + std::to_string(k + 1) + " (" + p.name + ")";
    return readScene(n, *t, k, label, dir, p) && readGripper(*t, label, p) &&
           readOperator(*t, label, dir, p);
  }

  // The part's scene (required for the first part), built once without MuJoCo so that a bad
  // [scene] key or value is reported here.
  bool readScene(const toml::node& n, const toml::table& t, std::size_t k, const std::string& label,
                 const fs::path& dir, WorldPart& p) {
    if (const auto* sc = t.get_as<std::string>("scene")) {
      p.scene = task(*sc, sc->get(), dir, (label + ": scene").c_str());
      if (!p.scene) return false;
      const taskfile::Scene& scene = p.scene->scene;
      p.gripper = scene.gripper;
      std::string err;
      const auto env = makeSceneOf(*p.scene, &err);
      if (!env) {
        error(*sc, label + ": scene '" + scene.env + "': " + err);
        return false;
      }
      if (k > 0 && !env->placeableAtArm()) {
        error(*sc, label + ": scene '" + scene.env +
                       "' cannot follow another scene (its force laws use world-fixed "
                       "geometry, so it cannot be built around a carried-over arm); it can "
                       "only be the first part's");
        return false;
      }
    } else if (t.get("scene")) {
      error(*t.get("scene"), label + ": scene: a task file name (\"file.toml\")");
      return false;
    } else if (k == 0) {
      error(n, label + ": the first part needs `scene = \"TASK.toml\"` (where the arm starts)");
      return false;
    }
    return true;
  }

  bool readGripper(const toml::table& t, const std::string& label, WorldPart& p) {
    if (const auto* g = t.get("gripper")) {
      const auto* gs = g->as_string();
      if (!gs || (gs->get() != "none" && gs->get() != "close" && gs->get() != "open")) {
        error(*g, label + ": gripper: one of \"none\", \"close\", \"open\"");
        return false;
      }
      p.gripper = gs->get();
    }
    return true;
  }

  // The operator script of another task file.
  bool readOperator(const toml::table& t, const std::string& label, const fs::path& dir,
                    WorldPart& p) {
    if (const auto* o = t.get("operator")) {
      const auto* os = o->as_string();
      if (!os) {
        error(*o, label + ": operator: a task file name (\"file.toml\")");
        return false;
      }
      const auto ot = task(*o, os->get(), dir, (label + ": operator").c_str());
      if (!ot) return false;
      const taskfile::Scene& os_scene = ot->scene;
      if (os_scene.operator_script.segments.empty() && !os_scene.operator_script.stop_time) {
        error(*o, label + ": operator: " + os_scene.file + " has no [operator] script");
        return false;
      }
      p.op = os_scene.operator_script;
      p.operator_file = os_scene.file;
    }
    return true;
  }
};

}  // namespace

WorldLoad loadWorld(const std::string& path) {
  return WorldLoader(path).run();
}

World worldOfScene(const SimTask& scene) {
  World w;
  w.name = scene.task.name;
  WorldPart p;
  p.name = scene.task.name;
  p.scene = scene;
  p.gripper = scene.scene.gripper;
  w.parts.push_back(std::move(p));
  return w;
}

WorldRunner::WorldRunner(World world, const RunOptions& opt)
    : world_(std::move(world)), opt_(opt) {}
WorldRunner::~WorldRunner() = default;

bool WorldRunner::setup() {
  scene_ = &*world_.parts.front().scene;
  RunOptions o = opt_;
  o.start_q.reset();
  r_ = std::make_unique<SimRunner>(*scene_, o);
  r_->setOperator(taskfile::OperatorScript{});  // the hand controller rests until a part's start
  scenes_ = 1;
  return r_->setup();
}

ValidationError WorldRunner::start(const GcmscParams& p) {
  change_.clear();
  // A set that would be refused changes nothing (no scene change either).
  const ValidationError ve = validate(p);
  if (!ve.ok()) return ve;
  if (!fault_.empty()) return ValidationError{ParamField::kNone, ParamReason::kOutOfRange, -1};
  const WorldPart& part = world_.part(started_);
  if (started_ > 0 && started_ < world_.parts.size() && part.scene) {
    // Scene change: the arm is carried over into the part's scene, built around it.
    const JointVec<6> q = r_->armJoints();
    t_off_ += r_->time();
    (void)r_->finish();
    RunOptions o = opt_;
    o.start_q = q;
    ++scenes_;
    if (!opt_.out_dir.empty()) o.out_dir = opt_.out_dir + "/scene" + std::to_string(scenes_);
    scene_ = &*part.scene;
    r_ = std::make_unique<SimRunner>(*scene_, o);
    r_->setOperator(taskfile::OperatorScript{});
    if (!r_->setup()) {
      fault_ = "part " + std::to_string(started_ + 1) + " (" + part.name + "): scene '" +
               scene_->scene.env + "' could not be built around the arm: " + r_->progress().result +
               ": " + r_->progress().error;
      return ValidationError{ParamField::kNone, ParamReason::kOutOfRange, -1};
    }
    change_ = "part " + std::to_string(started_ + 1) + " " + part.name + ": new scene '" +
              scene_->scene.env + "' from " + scene_->scene.file +
              ", built around the arm (settled, sensor biased again at the start)";
  }
  r_->setOperator(part.op);
  r_->setGripper(part.gripper);
  const ValidationError e = r_->start(p);
  if (e.ok()) ++started_;
  return e;
}

void WorldRunner::abort(GcmscResult cause) {
  r_->abort(cause);
}
bool WorldRunner::tick() {
  return r_->tick();
}
bool WorldRunner::running() const {
  return fault_.empty() && r_->running();
}
bool WorldRunner::faulted() const {
  return !fault_.empty() || r_->faulted();
}
std::string WorldRunner::faultText() const {
  if (!fault_.empty()) return fault_;
  return r_->progress().error;
}
double WorldRunner::time() const {
  return t_off_ + r_->time();
}
double WorldRunner::envValue() const {
  return r_->envValue();
}
const GcmscStatus& WorldRunner::status() const {
  return r_->status();
}
const RunResult& WorldRunner::progress() const {
  return r_->progress();
}
RunResult WorldRunner::finish() {
  return r_->finish();
}
const std::string& WorldRunner::sceneEnv() const {
  return scene_->scene.env;
}

}  // namespace gcmsc::sim
