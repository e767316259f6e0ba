// The uncertainty file (see uncertainty.hpp): loading, checking against the world, drawing.
#include "tools/umi/uncertainty.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include <toml++/toml.h>

#include "host_sim/envs/envs.hpp"
#include "host_sim/plant/arm_plant.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/taskfile/toml_errors.hpp"
#include "tools/umi/predict.hpp"

namespace gcmsc::umi {
namespace {

/// A sensor or operator key: its unit, the factor to SI and the range its values must keep.
struct KeyInfo {
  const char* unit;
  double to_si;
  double lo, hi;  ///< every value a distribution can draw must be within
  int axes;       ///< 1; 3: x, y, z; 6: one per joint j1 .. j6
};

const std::map<std::string, KeyInfo>& sensorKeys() {
  static const std::map<std::string, KeyInfo> k = {
      {"force_bias_n", {"N", 1.0, -100.0, 100.0, 3}},
      {"torque_bias_nmm", {"N-mm", 1e-3, -10000.0, 10000.0, 3}},
      {"force_noise_n", {"N", 1.0, 0.0, 20.0, 3}},
      {"torque_noise_nmm", {"N-mm", 1e-3, 0.0, 2000.0, 3}},
      {"force_scale", {"", 1.0, 0.5, 1.5, 3}},
      {"torque_scale", {"", 1.0, 0.5, 1.5, 3}},
  };
  return k;
}

// The arm beyond its models (sim::ArmVariation): a payload at the gripper, a factor on each
// joint's drive-train friction.
const std::map<std::string, KeyInfo>& armKeys() {
  static const std::map<std::string, KeyInfo> k = {
      {"payload_mass_kg", {"kg", 1.0, 0.0, 5.0, 1}},
      {"payload_com_mm", {"mm", 1e-3, -200.0, 200.0, 3}},
      {"friction_scale", {"", 1.0, 0.0, 5.0, 6}},
  };
  return k;
}

// The link between the station and the remote (host_sim/linkemu's parameters, both directions
// alike, as send's --delay --jitter --loss --dup --reorder --outage): times in seconds as send's
// options, probabilities as fractions.
const std::map<std::string, KeyInfo>& linkKeys() {
  static const std::map<std::string, KeyInfo> k = {
      {"delay_s", {"s", 1.0, 0.0, 60.0, 1}},
      {"jitter_s", {"s", 1.0, 0.0, 10.0, 1}},
      {"loss", {"", 1.0, 0.0, 1.0, 1}},
      {"dup", {"", 1.0, 0.0, 1.0, 1}},
      {"reorder", {"", 1.0, 0.0, 1.0, 1}},
      {"reorder_hold_s", {"s", 1.0, 0.0, 10.0, 1}},
      {"outage_start_s", {"s", 1.0, 0.0, 3600.0, 1}},
      {"outage_length_s", {"s", 1.0, 0.0, 3600.0, 1}},
  };
  return k;
}

const std::map<std::string, KeyInfo>& operatorKeys() {
  static const std::map<std::string, KeyInfo> k = {
      {"time_scale", {"", 1.0, 0.5, 2.0, 1}},
      {"amplitude_scale", {"", 1.0, 0.0, 2.0, 1}},
  };
  return k;
}

/// The interval a distribution's draws lie in (a normal: mean +- 6 std, the draws that matter).
void support(const UncertainParam& p, double* lo, double* hi) {
  if (p.dist == Dist::kNormal) {
    *lo = p.mean - 6.0 * p.std;
    *hi = p.mean + 6.0 * p.std;
  } else {
    *lo = p.min;
    *hi = p.max;
  }
}

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void setLink(linkemu::LinkEmuConfig& c, const std::string& key, double x) {
  if (key == "delay_s") c.delay = x;
  if (key == "jitter_s") c.jitter = x;
  if (key == "loss") c.loss = x;
  if (key == "dup") c.dup = x;
  if (key == "reorder") c.reorder = x;
  if (key == "reorder_hold_s") c.reorder_hold = x;
  if (key == "outage_start_s") c.outage_start = x;
  if (key == "outage_length_s") c.outage_length = x;
}

class Loader {
 public:
  Loader(const std::string& file, const sim::World& world) : e_(file), world_(world) {
    out_.u.file = file;
  }

  UncertaintyLoad run() {
    toml::table root;
    if (!e_.parse(root)) return finish();
    e_.checkKeys(root, {"uncertainty", "scene", "sensor", "operator", "arm", "link"}, "top level");
    if (const auto* u = root["uncertainty"].as_table()) {
      e_.checkKeys(*u, {"name", "description"}, "[uncertainty]");
      if (auto n = (*u)["name"].value<std::string>()) out_.u.name = *n;
    }
    if (out_.u.name.empty()) out_.u.name = "uncertainty";
    section(root, "scene");
    section(root, "sensor");
    section(root, "operator");
    section(root, "arm");
    section(root, "link");
    needs(root, "arm.payload_com_mm", "arm.payload_mass_kg", "a centre without a mass");
    needs(root, "link.outage_start_s", "link.outage_length_s", "a start without a length");
    needs(root, "link.reorder_hold_s", "link.reorder", "a hold without a reordering");
    if (out_.u.params.empty() && e_.errors.empty())
      e_.error(
          "declares no distribution ([scene.KEY], [sensor.KEY], [operator.KEY], [arm.KEY] or "
          "[link.KEY])");
    return finish();
  }

 private:
  UncertaintyLoad finish() {
    out_.errors = e_.errors;
    return std::move(out_);
  }

  /// A key that alone would move nothing: it needs the other beside it.
  void needs(const toml::table& root, const char* key, const char* other, const char* why) {
    const toml::node* c = root.at_path(key).node();
    if (c && !root.at_path(other).node())
      e_.error(*c, std::string(key) + ": needs [" + other + "] (" + why + " moves nothing)");
  }

  void section(const toml::table& root, const char* cls) {
    const toml::node* n = root.get(cls);
    if (!n) return;
    const auto* t = n->as_table();
    if (!t) {
      e_.error(*n, std::string(cls) + ": must be a table of [" + cls + ".KEY] distributions");
      return;
    }
    for (auto&& [k, v] : *t) param(cls, std::string(k.str()), v);
  }

  std::optional<double> num(const toml::table& t, const char* key, const std::string& name) {
    const toml::node* n = t.get(key);
    if (!n) {
      e_.error(t, name + ": needs " + key);
      return std::nullopt;
    }
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) {
      e_.error(*n, name + "." + key + ": must be a finite number");
      return std::nullopt;
    }
    return v;
  }

  /// The distribution of one table; false (errors recorded) if it is not well formed.
  bool distribution(const toml::table& t, const std::string& name, UncertainParam& p) {
    const auto d = t["dist"].value<std::string>();
    const std::map<std::string, Dist> kinds = {{"uniform", Dist::kUniform},
                                               {"normal", Dist::kNormal},
                                               {"truncated_normal", Dist::kTruncatedNormal}};
    if (!d || !kinds.count(*d)) {
      e_.error(t.get("dist") ? *t.get("dist") : static_cast<const toml::node&>(t),
               name + ".dist: must be \"uniform\", \"normal\" or \"truncated_normal\"");
      return false;
    }
    p.dist = kinds.at(*d);
    const bool bounded = p.dist != Dist::kNormal, gauss = p.dist != Dist::kUniform;
    std::set<std::string> allowed = {"dist"};
    if (bounded) allowed.insert({"min", "max"});
    if (gauss) allowed.insert({"mean", "std"});
    const std::size_t before = e_.errors.size();
    e_.checkKeys(t, allowed, name.c_str());
    std::optional<double> lo = 0, hi = 0, mean = 0, sd = 0;
    if (bounded) lo = num(t, "min", name), hi = num(t, "max", name);
    if (gauss) mean = num(t, "mean", name), sd = num(t, "std", name);
    if (!lo || !hi || !mean || !sd || e_.errors.size() != before) return false;
    p.min = *lo, p.max = *hi, p.mean = *mean, p.std = *sd;
    if (bounded && !(p.min < p.max)) {
      e_.error(*t.get("max"), name + ": max must be above min");
      return false;
    }
    if (gauss && !(p.std > 0)) {
      e_.error(*t.get("std"), name + ".std: must be above 0");
      return false;
    }
    if (p.dist == Dist::kTruncatedNormal &&
        (p.min > p.mean + 4.0 * p.std || p.max < p.mean - 4.0 * p.std)) {
      e_.error(t, name + ": [min, max] lies more than 4 std from the mean (nothing to draw)");
      return false;
    }
    return true;
  }

  void param(const char* cls, const std::string& key, const toml::node& v) {
    const std::string name = std::string(cls) + "." + key;
    const auto* t = v.as_table();
    if (!t) {
      e_.error(v, name + ": must be a table (dist = ..., and its parameters)");
      return;
    }
    UncertainParam p;
    p.cls = cls;
    p.key = key;
    p.where = e_.where(v.source());
    if (!distribution(*t, name, p)) return;
    double lo = 0, hi = 0;
    support(p, &lo, &hi);
    if (p.cls == "scene") {
      if (!sceneKeyFits(p, lo, hi, v)) return;
    } else {
      const auto& keys = p.cls == "sensor" ? sensorKeys()
                         : p.cls == "arm"  ? armKeys()
                         : p.cls == "link" ? linkKeys()
                                           : operatorKeys();
      const auto it = keys.find(key);
      if (it == keys.end()) {
        std::string list;
        for (const auto& kv : keys) list += (list.empty() ? "" : ", ") + kv.first;
        e_.error(v, name + ": unknown (known: " + list + ")");
        return;
      }
      if (lo < it->second.lo || hi > it->second.hi) {
        char b[200];
        const std::string u = *it->second.unit ? std::string(" ") + it->second.unit : "";
        std::snprintf(b, sizeof b, ": draws from %g to %g%s; must stay within %g .. %g%s%s", lo, hi,
                      u.c_str(), it->second.lo, it->second.hi, u.c_str(),
                      p.dist == Dist::kNormal ? " (a normal's 6 std: use truncated_normal)" : "");
        e_.error(v, name + b);
        return;
      }
      if (key == "time_scale" || key == "amplitude_scale") {
        bool any = false;
        for (const auto& part : world_.parts) any = any || !part.op.segments.empty();
        if (!any) {
          e_.error(v, name +
                          ": the world has no scripted operator (a world file's [operator] "
                          "parts: --world)");
          return;
        }
      }
      p.axes = it->second.axes;
    }
    out_.u.params.push_back(p);
  }

  /// A scene key: known by a scene of the world, and every drawn value accepted by it there.
  bool sceneKeyFits(const UncertainParam& p, double lo, double hi, const toml::node& v) {
    std::string unknown;
    bool known = false;
    std::set<std::string> seen;
    for (const auto& part : world_.parts) {
      // The first scene of each env only: the one the arm first meets (a later one of the same
      // env is a world's simulation convenience, e.g. the ungrasp's lug aligned: worlds.md).
      if (!part.scene || !seen.insert(part.scene->scene.env).second) continue;
      const taskfile::Scene& sc = part.scene->scene;
      for (double x : {lo, hi}) {
        sim::EnvOptions o;
        o.task = part.scene->task.name;
        for (const auto& kv : sc.values) o.scene[kv.first] = kv.second.value;
        o.scene[p.key] = x;
        std::string err;
        if (sim::makeEnv(sc.env, o, &err)) {
          known = true;
          continue;
        }
        if (err.find("scene." + p.key + ": unknown") != std::string::npos) {
          unknown = err;
          break;
        }
        char b[120];
        std::snprintf(b, sizeof b, ": a draw of %g (of %g .. %g) is refused by scene '", x, lo, hi);
        e_.error(v,
                 "scene." + p.key + b + sc.env + "': " + err +
                     (p.dist == Dist::kNormal ? " (a normal's 6 std: use truncated_normal)" : ""));
        return false;
      }
    }
    if (!known) e_.error(v, "scene." + p.key + ": not a key of the sequence's scenes: " + unknown);
    return known;
  }

  taskfile::TomlFileErrors e_;
  const sim::World& world_;
  UncertaintyLoad out_;
};

}  // namespace

std::string UncertaintyLoad::errorText() const {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

std::uint64_t sampleSeed(std::uint64_t campaign_seed, std::uint64_t k) {
  return splitmix(splitmix(campaign_seed) ^ (k * 0xD1B54A32D192ED03ull));
}

bool Uncertainty::hasLink() const {
  for (const auto& p : params)
    if (p.cls == "link") return true;
  return false;
}

std::vector<std::string> Uncertainty::variables() const {
  std::vector<std::string> v;
  for (const auto& p : params) {
    const std::string n = p.cls + "." + p.key;
    if (p.axes == 1)
      v.push_back(n);
    else if (p.axes == 3)
      for (const char* a : {".x", ".y", ".z"}) v.push_back(n + a);
    else
      for (int j = 1; j <= p.axes; ++j) v.push_back(n + ".j" + std::to_string(j));
  }
  return v;
}

std::vector<double> Uncertainty::draw(std::uint64_t sample_seed) const {
  std::mt19937_64 rng(sample_seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> v;
  for (const auto& p : params) {
    for (int a = 0; a < p.axes; ++a) {
      double x = 0;
      switch (p.dist) {
        case Dist::kUniform:
          x = p.min + (p.max - p.min) * u01(rng);
          break;
        case Dist::kNormal:
          x = p.mean + p.std * n01(rng);
          break;
        case Dist::kTruncatedNormal:
          do x = p.mean + p.std * n01(rng);
          while (x < p.min || x > p.max);  // rejection: the loader keeps [min, max] within 4 std
          break;
      }
      v.push_back(x);
    }
  }
  return v;
}

void Uncertainty::apply(const std::vector<double>& values, std::uint64_t sample_seed,
                        PredictOptions& po) const {
  std::map<std::string, double> scene;
  double time_scale = 1.0, amplitude_scale = 1.0;
  sim::FtSensorSpec ft = sim::defaultPlantSpec().ft;
  sim::ArmVariation arm;
  linkemu::LinkEmuConfig link;
  std::size_t i = 0;
  for (const auto& p : params) {
    for (int a = 0; a < p.axes; ++a, ++i) {
      const double x = values.at(i);
      const int f = a, t = 3 + a;  // force axis, torque axis
      if (p.cls == "scene") scene[p.key] = x;
      if (p.key == "time_scale") time_scale = x;
      if (p.key == "amplitude_scale") amplitude_scale = x;
      if (p.key == "force_bias_n") ft.bias(f) += x;
      if (p.key == "torque_bias_nmm") ft.bias(t) += 1e-3 * x;
      if (p.key == "force_noise_n") ft.noise_std(f) = x;
      if (p.key == "torque_noise_nmm") ft.noise_std(t) = 1e-3 * x;
      if (p.key == "force_scale") ft.gain(f) = x;
      if (p.key == "torque_scale") ft.gain(t) = x;
      if (p.key == "payload_mass_kg") arm.payload_mass_kg = x;
      if (p.key == "payload_com_mm") arm.payload_com_m(a) = 1e-3 * x;
      if (p.key == "friction_scale") arm.friction_scale[static_cast<std::size_t>(a)] = x;
      if (p.cls == "link") setLink(link, p.key, x);
    }
  }
  if (hasLink()) {
    link.seed = splitmix(splitmix(sample_seed) ^ 0x6c696e6bull);  // the link's own stream
    po.link = link;
  }
  po.ft = ft;
  po.arm = arm;
  po.noise_seed = static_cast<std::uint32_t>(splitmix(sample_seed) & 0xFFFFFFFFu);
  po.edit_world = [scene, time_scale, amplitude_scale](sim::World& w) {
    std::set<std::string> seen;
    for (auto& part : w.parts) {
      if (part.scene && seen.insert(part.scene->scene.env).second) {
        for (const auto& kv : scene) {
          // Only the scenes that know the key (the loader checked one does).
          sim::EnvOptions o;
          o.scene[kv.first] = kv.second;
          std::string err;
          if (sim::makeEnv(part.scene->scene.env, o, &err) ||
              err.find("scene." + kv.first + ": unknown") == std::string::npos)
            part.scene->scene.values[kv.first] = taskfile::SceneValue{kv.second};
        }
      }
      for (auto& s : part.op.segments) {
        s.t0 *= time_scale;
        s.t1 *= time_scale;
        s.delta *= amplitude_scale;
      }
      if (part.op.stop_time) *part.op.stop_time *= time_scale;
    }
  };
}

std::string Uncertainty::describe() const {
  std::string s;
  for (const auto& p : params) {
    char b[200];
    if (p.dist == Dist::kUniform)
      std::snprintf(b, sizeof b, "uniform %g .. %g", p.min, p.max);
    else if (p.dist == Dist::kNormal)
      std::snprintf(b, sizeof b, "normal mean %g std %g", p.mean, p.std);
    else
      std::snprintf(b, sizeof b, "truncated normal mean %g std %g in %g .. %g", p.mean, p.std,
                    p.min, p.max);
    s += "  " + p.cls + "." + p.key +
         (p.axes == 3   ? " (per axis)"
          : p.axes == 6 ? " (per joint)"
                        : "") +
         ": " + b + "\n";
  }
  return s;
}

UncertaintyLoad loadUncertainty(const std::string& file, const sim::World& world) {
  return Loader(file, world).run();
}

}  // namespace gcmsc::umi
