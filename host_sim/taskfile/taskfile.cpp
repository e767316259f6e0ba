#include "host_sim/taskfile/taskfile.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "host_sim/taskfile/loader.hpp"

namespace gcmsc::taskfile {

std::string LoadResult::errorText() const {
  std::string s;
  for (const auto& e : errors) s += e.toString() + "\n";
  return s;
}

namespace detail {

void Loader::readTask(Section& s) {
  if (auto v = s.string("name", Need::kRequired)) {
    if (v->empty()) s.error("name", "must not be empty");
    task.name = *v;
  }
  if (auto v = s.string("env", Need::kRequired, kEnvironments)) scene.env = *v;
  if (auto v = s.string("notes", Need::kOptional)) task.notes = *v;
  if (auto v = s.string("gripper", Need::kOptional, {"none", "close", "open"})) scene.gripper = *v;
  s.finish();
}

void Loader::run(const toml::table& root) {
  Section top(&root, "", file, errors, map, {1, 1});
  Section t = top.table("task", Need::kRequired);
  if (t.present()) readTask(t);
  Section sys = top.table("system", Need::kOptional);
  if (sys.present()) readSystem(sys);
  Section fus = top.table("fusion", Need::kRequired);
  if (fus.present()) readFusion(fus);
  const auto& f = task.params.fusion;
  Section traj = top.table("trajectory", Need::kRequired);
  if (traj.present()) readTrajectory(traj, f.trajectory);

  Section sensor = top.table("sensor", Need::kOptional);
  struct Src {
    const char* name;
    bool on;
    const char* fusion_key;
    void (Loader::*read)(Section&);
  };
  const Src srcs[] = {{"force", f.force, "force", &Loader::readForce},
                      {"dither", f.dither, "dither", &Loader::readDither},
                      {"teleop", f.teleop, "teleop", &Loader::readTeleop},
                      {"joint", f.jointSensor, "jointSensor", &Loader::readJoint},
                      {"springs", f.springs, "springs", &Loader::readSprings},
                      {"field", f.field, "field", &Loader::readField}};
  for (const auto& src : srcs) {
    Section sec = sensor.table(src.name, Need::kOptional);
    if (sec.present()) {
      (this->*src.read)(sec);
    } else if (src.on && fus.present()) {
      fus.error(src.fusion_key,
                std::string("source is on but section [sensor.") + src.name + "] is missing");
    }
  }
  sensor.finish();
  Section mon = top.table("monitor", Need::kRequired);
  if (mon.present()) readMonitor(mon);
  Section op = top.table("operator", Need::kOptional);
  if (op.present()) readOperator(op);
  Section sc = top.table("scene", Need::kOptional);
  if (sc.present()) readScene(sc);
  top.finish();
}

}  // namespace detail

namespace {

using detail::Loader;

LoadResult finishLoad(Loader& l) {
  LoadResult r;
  if (l.errors.empty()) {
    ValidationError v = validate(l.task.params);
    if (!v.ok()) {
      std::string key = keyFor(v.field);
      std::string shown = key;
      if (v.index >= 0) shown += "[" + std::to_string(v.index) + "]";
      auto p = l.map.find(shown);
      l.errors.push_back({l.map.fileOf(shown), p.first, p.second, shown,
                          std::string("rejected by validate(): ") + toString(v.reason) + " (" +
                              toString(v.field) + ")"});
    }
  }
  if (l.errors.empty()) {
    l.task.file = l.file;
    l.scene.file = l.file;
    r.task = std::move(l.task);
    r.scene = std::move(l.scene);
  }
  r.errors = std::move(l.errors);
  return r;
}

/// One --set override "dotted.key=value" written into root: the value is read as TOML (a
/// number, array, inline table or string) whose source is named "--set dotted.key", so the
/// loader's errors about it name the override. False with an error when it is malformed or its
/// path runs through a value that is not a table.
bool applyOverride(toml::table& root, const std::string& o, Errors& errors) {
  const auto eq = o.find('=');
  const std::string key = o.substr(0, std::min(eq, o.size()));
  const std::string src = "--set " + key;
  auto bad = [&](const std::string& why) {
    errors.push_back({src, 0, 0, key, why});
    return false;
  };
  if (eq == std::string::npos || key.empty() || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos) {
    return bad("expected --set section.key=value");
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.substr(eq + 1), std::string_view(src));
  } catch (const toml::parse_error& e) {
    return bad("not a TOML value: " + std::string(e.description()));
  }
  toml::table* t = &root;
  std::size_t at = 0;
  for (std::size_t dot; (dot = key.find('.', at)) != std::string::npos; at = dot + 1) {
    const std::string part = key.substr(at, dot - at);
    toml::node* n = t->get(part);
    if (!n) n = &t->insert(part, toml::table{}).first->second;
    t = n->as_table();
    if (!t) return bad("'" + key.substr(0, dot) + "' is a value, not a section");
  }
  t->insert_or_assign(key.substr(at), std::move(*parsed.get("v")));
  return true;
}

}  // namespace

LoadResult loadString(std::string_view text, const std::string& file,
                      const std::vector<std::string>& overrides) {
  Loader l;
  l.file = file;
  l.map.file = file;
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    LoadResult r;
    const auto& b = e.source().begin;
    r.errors.push_back({file, static_cast<int>(b.line), static_cast<int>(b.column), "",
                        std::string("TOML syntax error: ") + std::string(e.description())});
    return r;
  }
  for (const auto& o : overrides) (void)applyOverride(root, o, l.errors);
  if (!l.errors.empty()) {
    LoadResult r;
    r.errors = std::move(l.errors);
    return r;
  }
  l.run(root);
  return finishLoad(l);
}

LoadResult loadFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult r;
    r.errors.push_back({path, 0, 0, "", "cannot open file"});
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadString(ss.str(), path, overrides);
}

}  // namespace gcmsc::taskfile
