// Sequence files (see sequence.hpp).
#include "tools/umi/sequence.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/uplink/messages.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/toml_errors.hpp"

namespace gcmsc::umi {
namespace fs = std::filesystem;

std::string SequenceResult::errorText() const {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

std::uint32_t defaultAcceptMask() {
  return uplink::resultBit(GcmscResult::kEndConditionsMet) |
         uplink::resultBit(GcmscResult::kEndTime) | uplink::resultBit(GcmscResult::kOperatorEnd);
}

bool resultFromName(const std::string& name, GcmscResult& out) {
  for (int r = static_cast<int>(GcmscResult::kPosThreshold);
       r <= static_cast<int>(kLastGcmscResult); ++r) {
    if (name == toString(static_cast<GcmscResult>(r))) {
      out = static_cast<GcmscResult>(r);
      return true;
    }
  }
  return false;
}

std::string acceptNames(std::uint32_t mask) {
  std::string s;
  for (int r = 0; r <= static_cast<int>(kLastGcmscResult); ++r) {
    if (mask & uplink::resultBit(static_cast<GcmscResult>(r))) {
      if (!s.empty()) s += ",";
      s += toString(static_cast<GcmscResult>(r));
    }
  }
  return s;
}

std::string stepAcceptNames(const Step& s) {
  if (!s.is_gripper) return acceptNames(s.accept_mask);
  std::string out;
  for (int r = 0; r <= static_cast<int>(uplink::kLastGripperResult); ++r) {
    const auto g = static_cast<uplink::GripperResultCode>(r);
    if (s.grip.accept_mask & uplink::gripperResultBit(g)) {
      if (!out.empty()) out += ",";
      out += toString(g);
    }
  }
  return out;
}

namespace {

class Loader : public taskfile::TomlFileErrors {
 public:
  explicit Loader(std::string file) : TomlFileErrors(std::move(file)) {}

  /// Leaf (dotted path, node) pairs of an override table; tables are descended into.
  void flatten(const toml::table& t, const std::string& prefix,
               std::vector<std::pair<std::string, const toml::node*>>& out, int depth) {
    if (depth > 8) return;
    for (auto&& [k, v] : t) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (v.is_table()) {
        flatten(*v.as_table(), key, out, depth + 1);
      } else {
        out.emplace_back(key, &v);
      }
    }
  }

  /// Sets `path` in root to a copy of v (creating intermediate tables).
  static bool setPath(toml::table& root, const std::string& path, const toml::node& v) {
    toml::table* t = &root;
    std::stringstream ss(path);
    std::string part;
    std::vector<std::string> parts;
    while (std::getline(ss, part, '.')) parts.push_back(part);
    if (parts.empty()) return false;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      toml::node* n = t->get(parts[i]);
      if (!n) {
        t->insert_or_assign(parts[i], toml::table{});
        n = t->get(parts[i]);
      }
      if (!n->is_table()) return false;
      t = n->as_table();
    }
    const std::string& leaf = parts.back();
    if (auto* x = v.as_integer())
      t->insert_or_assign(leaf, x->get());
    else if (auto* x2 = v.as_floating_point())
      t->insert_or_assign(leaf, x2->get());
    else if (auto* x3 = v.as_boolean())
      t->insert_or_assign(leaf, x3->get());
    else if (auto* x4 = v.as_string())
      t->insert_or_assign(leaf, x4->get());
    else if (auto* x5 = v.as_array())
      t->insert_or_assign(leaf, *x5);
    else
      return false;
    return true;
  }

  struct RawStep {
    const toml::table* t = nullptr;
    std::string macro;                            // the macro it came from, "" for a top-level step
    const toml::table* outer_override = nullptr;  // the `use` step's override
    const toml::array* outer_accept = nullptr;
    std::string outer_name;
  };

  /// A step's `name` (it labels the step's results and log lines): false, with an error, if
  /// present and not a string or empty; `out` is left as it is when there is none.
  bool stepName(const toml::table& t, std::string& out) {
    const toml::node* n = t.get("name");
    if (!n) return true;
    const auto* s = n->as_string();
    if (!s || s->get().empty()) {
      error(*n, "name: must be a string that is not empty (it labels the step's results)");
      return false;
    }
    out = s->get();
    return true;
  }

  bool acceptMask(const toml::array* a, std::uint32_t& mask) {
    if (!a) return true;
    mask = 0;
    bool ok = true;
    for (auto&& n : *a) {
      GcmscResult r;
      const auto* s = n.as_string();
      if (!s || !resultFromName(s->get(), r)) {
        error(n, "accept: not a result code name (e.g. \"end_conditions_met\", \"pos_threshold\")");
        ok = false;
        continue;
      }
      mask |= uplink::resultBit(r);
    }
    if (ok && mask == 0) {
      error(*a, "accept: empty list (the sequence could never continue)");
      ok = false;
    }
    return ok;
  }

  /// A number key in the file's units, converted by `scale` to SI; false (and an error naming
  /// the key) if present and not a number.
  bool number(const toml::table& t, const char* key, double scale, double& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const std::optional<double> v = n->value<double>();
    if (!v) {
      error(*n, std::string(key) + ": must be a number");
      return false;
    }
    out = *v * scale;
    return true;
  }

  /// `gripper = "open" | "close" | "move_to"` with width_mm, force_n, speed_mm_s, timeout_ms
  /// (the paper's units, converted here) and accept (gripper result names). Checked with the
  /// executive's own GripperCommand::check, the error naming the step's key.
  void buildGripperStep(const RawStep& rs, Sequence& seq) {
    const toml::table& t = *rs.t;
    if (!checkKeys(t,
                   {"gripper", "name", "accept", "width_mm", "force_n", "speed_mm_s", "timeout_ms"},
                   "gripper step"))
      return;
    if (rs.outer_override) error(*rs.outer_override, "gripper step: `override` does not apply");
    const auto* op = t.get_as<std::string>("gripper");
    Step s;
    s.is_gripper = true;
    uplink::GripperOrder& g = s.grip;
    if (!op || !enumFromName(op->get(), g.op)) {
      error(*t.get("gripper"), "gripper: must be \"open\", \"close\" or \"move_to\"");
      return;
    }
    std::string base = "gripper_" + op->get();
    if (!stepName(t, base)) return;
    const std::string& group = rs.outer_name.empty() ? rs.macro : rs.outer_name;
    s.label = group.empty() ? base : group + "/" + base;
    if (g.op == uplink::GripperOp::kMoveTo && !t.get("width_mm")) {
      error(t, "gripper step '" + s.label + "': move_to needs width_mm");
      return;
    }
    if (g.op == uplink::GripperOp::kClose && !t.get("force_n")) {
      error(t, "gripper step '" + s.label + "': close needs force_n (the grasp force)");
      return;
    }
    g.speed_m_s = 0.02;
    g.timeout_s = 5.0;
    if (!number(t, "width_mm", 1e-3, g.width_m) || !number(t, "force_n", 1.0, g.force_limit_n) ||
        !number(t, "speed_mm_s", 1e-3, g.speed_m_s) || !number(t, "timeout_ms", 1e-3, g.timeout_s))
      return;
    const board::GripperRequestError e = board::GripperCommand::check(sim::gripperRequestOf(g));
    if (e != board::GripperRequestError::kOk) {
      static const std::map<std::string, const char*> keys = {{"width", "width_mm"},
                                                              {"force_limit", "force_n"},
                                                              {"speed", "speed_mm_s"},
                                                              {"timeout", "timeout_ms"}};
      const auto k = keys.find(board::fieldOf(e));
      const char* key = k == keys.end() ? "gripper" : k->second;
      const toml::node* n = t.get(key);
      error(n ? *n : t, "gripper step '" + s.label + "': " + key + ": " + board::toString(e));
      return;
    }
    g.accept_mask = uplink::gripperResultBit(g.op == uplink::GripperOp::kClose
                                                 ? uplink::GripperResultCode::kClosedOnObject
                                                 : uplink::GripperResultCode::kReachedWidth);
    const toml::array* acc = rs.outer_accept ? rs.outer_accept : t.get_as<toml::array>("accept");
    if (acc) {
      g.accept_mask = 0;
      for (auto&& n : *acc) {
        uplink::GripperResultCode r{};
        const auto* str = n.as_string();
        if (!str || !enumFromName(str->get(), r) ||
            static_cast<int>(r) < static_cast<int>(uplink::GripperResultCode::kReachedWidth)) {
          error(n,
                "accept: not a gripper result name (e.g. \"closed_on_object\", "
                "\"reached_width\", \"closed_empty\", \"blocked\")");
          return;
        }
        g.accept_mask |= uplink::gripperResultBit(r);
      }
      if (g.accept_mask == 0) {
        error(*acc, "accept: empty list (the sequence could never continue)");
        return;
      }
    }
    s.accept_mask = 0;
    seq.steps.push_back(std::move(s));
  }

  void buildStep(const RawStep& rs, const fs::path& task_dir, Sequence& seq) {
    const toml::table& t = *rs.t;
    if (t.get("gripper")) {
      if (t.get("task")) error(t, "step: `gripper` and `task` are exclusive");
      buildGripperStep(rs, seq);
      return;
    }
    if (!checkKeys(t, {"task", "name", "accept", "override", "use"}, "step")) return;
    const auto* task = t.get_as<std::string>("task");
    if (!task) {
      error(t, "step: needs `task = \"file.toml\"` (or `use = \"macro\"` at the top level)");
      return;
    }
    Step s;
    std::string base = fs::path(task->get()).stem().string();
    if (!stepName(t, base)) return;
    const std::string& group = rs.outer_name.empty() ? rs.macro : rs.outer_name;
    s.label = group.empty() ? base : group + "/" + base;
    fs::path p = task->get();
    if (p.is_relative()) p = task_dir / p;
    s.task_path = p.lexically_normal().string();
    s.accept_mask = defaultAcceptMask();
    if (!acceptMask(t.get_as<toml::array>("accept"), s.accept_mask)) return;
    if (rs.outer_accept && !acceptMask(rs.outer_accept, s.accept_mask)) return;

    toml::table root;
    try {
      root = toml::parse_file(s.task_path);
    } catch (const toml::parse_error& e) {
      error(*task, "task file " + s.task_path + ": " + std::string(e.description()));
      return;
    }
    std::vector<std::pair<std::string, const toml::node*>> ov;
    if (const auto* o = t.get_as<toml::table>("override")) flatten(*o, "", ov, 0);
    if (rs.outer_override) flatten(*rs.outer_override, "", ov, 0);
    for (const auto& [key, node] : ov) {
      if (!setPath(root, key, *node)) {
        error(*node, "override '" + key + "': cannot set this key in " + s.task_path);
        return;
      }
      std::ostringstream v;
      node->visit([&v](auto&& x) { v << x; });
      s.overrides.push_back(key + " = " + v.str());
    }
    std::ostringstream text;
    text << root;
    const auto loaded = taskfile::loadString(text.str(), s.task_path);
    if (!loaded.ok()) {
      std::string msg = loaded.errorText();
      while (!msg.empty() && msg.back() == '\n') msg.pop_back();
      error(t, "step '" + s.label + "'" + (ov.empty() ? "" : " (after its overrides)") +
                   ": the task file is not valid:\n  " + msg);
      return;
    }
    const FieldParams& f = loaded.task->params.field;
    if (loaded.task->params.fusion.field || f.fieldMonitor) {
      // The uplink's parameter encoding has no field: the remote site would run without it.
      error(t, "step '" + s.label +
                   "': the virtual force field ([sensor.field]) is not carried by the uplink; "
                   "the remote site would run this step without it");
      return;
    }
    s.task = *loaded.task;
    s.scene = *loaded.scene;
    seq.steps.push_back(std::move(s));
  }

  SequenceResult run() {
    SequenceResult res;
    toml::table root;
    if (!parse(root)) {
      res.errors = errors;
      return res;
    }
    checkKeys(root, {"sequence", "macro", "step"}, "sequence file");
    Sequence seq;
    seq.file = file_;
    fs::path task_dir = fs::path(file_).parent_path();
    if (const auto* s = root.get_as<toml::table>("sequence")) {
      checkKeys(*s, {"name", "task_dir"}, "[sequence]");
      if (const auto* n = s->get_as<std::string>("name")) seq.name = n->get();
      if (const auto* d = s->get_as<std::string>("task_dir")) {
        fs::path dp = d->get();
        task_dir = dp.is_relative() ? task_dir / dp : dp;
      }
    } else {
      error("missing [sequence] table (name, task_dir)");
    }
    std::map<std::string, const toml::array*> macros;
    if (const auto* m = root.get_as<toml::table>("macro")) {
      for (auto&& [k, v] : *m) {
        const auto* mt = v.as_table();
        const toml::array* steps = mt ? mt->get_as<toml::array>("steps") : nullptr;
        if (!mt || !checkKeys(*mt, {"steps", "notes"}, "macro") || !steps || steps->empty()) {
          error(v, "macro '" + std::string(k.str()) +
                       "': needs a non-empty `steps = [ {task = ...}, ... ]`");
          continue;
        }
        macros[std::string(k.str())] = steps;
      }
    }
    const auto* steps = root.get_as<toml::array>("step");
    if (!steps || steps->empty()) error("no [[step]] entries: nothing to do");
    if (steps) {
      for (auto&& n : *steps) {
        const auto* t = n.as_table();
        if (!t) {
          error(n, "[[step]] must be a table");
          continue;
        }
        if (const auto* use = t->get_as<std::string>("use")) {
          checkKeys(*t, {"use", "name", "accept", "override"}, "step");
          if (t->get("task")) error(*t, "step: `use` and `task` are exclusive");
          const auto it = macros.find(use->get());
          if (it == macros.end()) {
            error(*use, "unknown macro '" + use->get() + "'");
            continue;
          }
          std::string nm;
          if (!stepName(*t, nm)) continue;
          for (auto&& ms : *it->second) {
            const auto* mt = ms.as_table();
            if (!mt) {
              error(ms, "macro steps must be tables");
              continue;
            }
            if (mt->get("use")) {
              error(ms, "macros cannot use other macros");
              continue;
            }
            RawStep rs{mt, use->get(), t->get_as<toml::table>("override"),
                       t->get_as<toml::array>("accept"), nm};
            buildStep(rs, task_dir, seq);
          }
        } else {
          buildStep(RawStep{t, "", nullptr, nullptr, ""}, task_dir, seq);
        }
      }
    }
    res.errors = errors;
    res.ok = errors.empty();
    if (res.ok) res.sequence = std::move(seq);
    return res;
  }
};

}  // namespace

SequenceResult loadSequence(const std::string& path) {
  return Loader(path).run();
}

}  // namespace gcmsc::umi
