#include "host_sim/taskfile/toml_reader.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace gcmsc::taskfile {

std::string Error::toString() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ':' << line << ':' << column;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}

namespace {

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

const char* typeName(const toml::node* n) {
  switch (n->type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

/// The source name of n when it is not `file` (a value given by a --set override), else "".
std::string originOf(const toml::node* n, const std::string& file) {
  if (!n || !n->source().path || *n->source().path == file) return "";
  return *n->source().path;
}

std::pair<int, int> pos(const toml::node* n) {
  if (!n) return {0, 0};
  const auto& b = n->source().begin;
  return {static_cast<int>(b.line), static_cast<int>(b.column)};
}

}  // namespace

std::string Range::describe() const {
  std::string u = *unit ? std::string(" ") + unit : std::string();
  if (std::isinf(hi) && std::isinf(lo)) return "a finite number" + u;
  if (std::isinf(hi)) return std::string(open_lo ? "> " : ">= ") + fmt(lo) + u;
  return std::string("in ") + (open_lo ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]" + u;
}
Range anyFinite(const char* unit) {
  return {-INFINITY, INFINITY, false, unit};
}
Range nonNegative(const char* unit) {
  return {0.0, INFINITY, false, unit};
}
Range positive(const char* unit) {
  return {0.0, INFINITY, true, unit};
}
Range between(double lo, double hi, const char* unit) {
  return {lo, hi, false, unit};
}

std::pair<int, int> SourceMap::find(const std::string& key) const {
  // Exact key first, then the longest recorded prefix (a field inside a transform or vector).
  auto it = where.find(key);
  if (it != where.end()) return it->second;
  std::string k = key;
  while (!k.empty()) {
    auto cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k.resize(cut);
    it = where.find(k);
    if (it != where.end()) return it->second;
  }
  return {0, 0};
}

std::string SourceMap::fileOf(const std::string& key) const {
  std::string k = key;
  while (!k.empty()) {
    const auto it = origin.find(k);
    if (it != origin.end()) return it->second;
    const auto cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k.resize(cut);
  }
  return file;
}

Section::Section(const toml::table* t, std::string path, std::string file, Errors& errors,
                 SourceMap& map, std::pair<int, int> where)
    : table_(t),
      path_(std::move(path)),
      file_(std::move(file)),
      errors_(&errors),
      map_(&map),
      where_(where) {
  if (t) {
    auto p = pos(t);
    if (p.first > 0) where_ = p;
    if (!path_.empty()) map_->where[path_] = where_;
  }
}

std::string Section::dotted(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

std::string Section::fileOf(std::string_view key) const {
  return map_->fileOf(dotted(key));
}

std::pair<int, int> Section::where(std::string_view key) const {
  auto p = map_->find(dotted(key));
  return p.first > 0 ? p : where_;
}

void Section::error(std::string_view key, const std::string& message) {
  auto p = where(key);
  const std::string from = fileOf(key);
  if (from != file_) p = {0, 0};
  errors_->push_back({from, p.first, p.second, dotted(key), message});
}

void Section::errorAt(const toml::node* n, const std::string& key, const std::string& message) {
  auto p = n ? pos(n) : where_;
  if (p.first == 0) p = where_;
  const std::string from = originOf(n, file_);
  if (!from.empty()) p = {0, 0};  // the override's own text has no place in the file
  errors_->push_back({from.empty() ? file_ : from, p.first, p.second, key, message});
}

const toml::node* Section::get(std::string_view key, Need need) {
  used_.insert(std::string(key));
  const toml::node* n = table_ ? table_->get(key) : nullptr;
  if (!n) {
    if (need == Need::kRequired) {
      errorAt(nullptr, dotted(key),
              table_ ? "missing required key"
                     : "missing required key (section [" + path_ + "] is absent)");
    }
    return nullptr;
  }
  const std::string from = originOf(n, file_);
  map_->where[dotted(key)] = from.empty() ? pos(n) : std::pair<int, int>{0, 0};
  if (!from.empty()) map_->origin[dotted(key)] = from;
  return n;
}

bool Section::readNumber(const toml::node* n, const std::string& key, const Range& r, double& out) {
  if (n->is_integer()) {
    out = static_cast<double>(n->as_integer()->get());
  } else if (n->is_floating_point()) {
    out = n->as_floating_point()->get();
  } else {
    errorAt(n, key, std::string("expected a number, got ") + typeName(n));
    return false;
  }
  if (!std::isfinite(out)) {
    errorAt(n, key, "value " + fmt(out) + " is not finite");
    return false;
  }
  if (!r.contains(out)) {
    errorAt(n, key, "value " + fmt(out) + " out of range: must be " + r.describe());
    return false;
  }
  return true;
}

std::optional<double> Section::number(std::string_view key, Need need, const Range& r) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  double v = 0;
  if (!readNumber(n, dotted(key), r, v)) return std::nullopt;
  return v;
}

std::optional<long long> Section::integer(std::string_view key, Need need, long long lo,
                                          long long hi) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  if (!n->is_integer()) {
    errorAt(n, dotted(key), std::string("expected an integer, got ") + typeName(n));
    return std::nullopt;
  }
  long long v = n->as_integer()->get();
  if (v < lo || v > hi) {
    errorAt(n, dotted(key),
            "value " + std::to_string(v) + " out of range: must be in [" + std::to_string(lo) +
                ", " + std::to_string(hi) + "]");
    return std::nullopt;
  }
  return v;
}

std::optional<bool> Section::boolean(std::string_view key, Need need) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) {
    errorAt(n, dotted(key), std::string("expected true or false, got ") + typeName(n));
    return std::nullopt;
  }
  return n->as_boolean()->get();
}

std::optional<std::string> Section::string(std::string_view key, Need need,
                                           const std::vector<std::string>& allowed) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  if (!n->is_string()) {
    errorAt(n, dotted(key), std::string("expected a string, got ") + typeName(n));
    return std::nullopt;
  }
  std::string v = n->as_string()->get();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "\"" : ", \"") + a + "\"";
    }
    if (!ok) {
      errorAt(n, dotted(key), "value \"" + v + "\" is not one of " + list);
      return std::nullopt;
    }
  }
  return v;
}

bool Section::numbers(std::string_view key, Need need, int count, const Range& r, double* out,
                      const std::vector<Range>& per_element) {
  const toml::node* n = get(key, need);
  if (!n) return false;
  const toml::array* a = n->as_array();
  if (!a) {
    errorAt(n, dotted(key),
            "expected an array of " + std::to_string(count) + " numbers, got " + typeName(n));
    return false;
  }
  if (static_cast<int>(a->size()) != count) {
    errorAt(n, dotted(key),
            "expected " + std::to_string(count) + " numbers, got " + std::to_string(a->size()));
    return false;
  }
  bool ok = true;
  for (int i = 0; i < count; ++i) {
    const Range& ri = per_element.empty() ? r : per_element[static_cast<size_t>(i)];
    std::string k = dotted(key) + "[" + std::to_string(i) + "]";
    ok = readNumber(a->get(static_cast<size_t>(i)), k, ri, out[i]) && ok;
  }
  return ok;
}

bool Section::selection(std::string_view key, Need need, int count, bool* out) {
  const toml::node* n = get(key, need);
  if (!n) return false;
  const toml::array* a = n->as_array();
  if (!a || static_cast<int>(a->size()) != count) {
    errorAt(n, dotted(key), "expected an array of " + std::to_string(count) + " values 0 or 1");
    return false;
  }
  bool ok = true;
  for (int i = 0; i < count; ++i) {
    const toml::node* e = a->get(static_cast<size_t>(i));
    std::string k = dotted(key) + "[" + std::to_string(i) + "]";
    if (!e->is_integer() || (e->as_integer()->get() != 0 && e->as_integer()->get() != 1)) {
      errorAt(e, k, "a selection vector element must be 0 or 1");
      ok = false;
      continue;
    }
    out[i] = e->as_integer()->get() == 1;
  }
  return ok;
}

std::optional<std::vector<std::string>> Section::names(std::string_view key, Need need,
                                                       const std::vector<std::string>& allowed) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) {
    errorAt(n, dotted(key), std::string("expected an array of names, got ") + typeName(n));
    return std::nullopt;
  }
  std::vector<std::string> out;
  bool ok = true;
  for (size_t i = 0; i < a->size(); ++i) {
    const toml::node* e = a->get(i);
    std::string k = dotted(key) + "[" + std::to_string(i) + "]";
    if (!e->is_string()) {
      errorAt(e, k, std::string("expected a name (string), got ") + typeName(e));
      ok = false;
      continue;
    }
    std::string v = e->as_string()->get();
    bool known = false;
    std::string list;
    for (const auto& s : allowed) {
      known = known || s == v;
      list += (list.empty() ? "" : ", ") + s;
    }
    if (!known) {
      errorAt(e, k, "\"" + v + "\" is not one of " + list);
      ok = false;
      continue;
    }
    for (const auto& prev : out) {
      if (prev == v) {
        errorAt(e, k, "\"" + v + "\" is listed twice");
        ok = false;
      }
    }
    out.push_back(v);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<RawTransform> Section::transform(std::string_view key, Need need) {
  const toml::node* n = get(key, need);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) {
    errorAt(n, dotted(key),
            std::string("expected a transform { translation_mm = [x, y, z], rpy_deg = [r, p, y] }"
                        ", got ") +
                typeName(n));
    return std::nullopt;
  }
  Section s(t, dotted(key), file_, *errors_, *map_, pos(n));
  RawTransform out;
  size_t before = errors_->size();
  double v3[3];
  if (s.numbers("translation_mm", Need::kOptional, 3, anyFinite("mm"), v3)) {
    out.translation_mm = {v3[0], v3[1], v3[2]};
  }
  bool has_rpy = t->contains("rpy_deg");
  bool has_axis = t->contains("axis") || t->contains("angle_deg");
  if (has_rpy && has_axis) {
    s.error("", "give either rpy_deg or axis + angle_deg, not both");
  }
  if (has_rpy) {
    if (s.numbers("rpy_deg", Need::kRequired, 3, between(-360, 360, "deg"), v3)) {
      out.rpy_deg = {v3[0], v3[1], v3[2]};
      out.has_rpy = true;
    }
  } else if (has_axis) {
    if (s.numbers("axis", Need::kRequired, 3, anyFinite(""), v3)) {
      double norm = std::sqrt(v3[0] * v3[0] + v3[1] * v3[1] + v3[2] * v3[2]);
      if (norm < 1e-9) {
        s.error("axis", "rotation axis must be non-zero");
      } else {
        out.axis = {v3[0] / norm, v3[1] / norm, v3[2] / norm};
      }
    }
    if (auto a = s.number("angle_deg", Need::kRequired, between(-360, 360, "deg"))) {
      out.angle_deg = *a;
    }
  }
  if (t->contains("relative")) {
    (void)s.get("relative", Need::kOptional);  // reported here, not again as an unknown key
    s.error("relative",
            "not a transform key: trajectory.trTnDest is the paper's destination of TN in BASE; "
            "a destination relative to NOM's start is the extension key trajectory."
            "trTnDestRelative = { translation_mm = [...], rpy_deg = [...] }");
  }
  s.finish();
  if (errors_->size() != before) return std::nullopt;
  return out;
}

Section Section::table(std::string_view key, Need need) {
  const toml::node* n = get(key, need);
  if (!n) return Section(nullptr, dotted(key), file_, *errors_, *map_, where_);
  const toml::table* t = n->as_table();
  if (!t) {
    errorAt(n, dotted(key), std::string("expected a table, got ") + typeName(n));
    // Returned as absent; its keys are then reported missing only if required.
    return Section(nullptr, dotted(key), file_, *errors_, *map_, pos(n));
  }
  return Section(t, dotted(key), file_, *errors_, *map_, pos(n));
}

std::vector<Section> Section::tables(std::string_view key, Need need) {
  std::vector<Section> out;
  const toml::node* n = get(key, need);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) {
    errorAt(n, dotted(key), std::string("expected an array of tables, got ") + typeName(n));
    return out;
  }
  for (size_t i = 0; i < a->size(); ++i) {
    const toml::node* e = a->get(i);
    std::string k = dotted(key) + "[" + std::to_string(i) + "]";
    if (!e->is_table()) {
      errorAt(e, k, std::string("expected a table, got ") + typeName(e));
      continue;
    }
    out.emplace_back(e->as_table(), k, file_, *errors_, *map_, pos(e));
  }
  return out;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!table_) return out;
  for (auto&& [k, v] : *table_) {
    (void)v;
    out.push_back(std::string(k.str()));
  }
  return out;
}

void Section::finish() {
  if (!table_) return;
  for (auto&& [k, v] : *table_) {
    if (used_.count(k.str()) == 0) {
      const auto& b = k.source().begin;
      std::pair<int, int> p{static_cast<int>(b.line), static_cast<int>(b.column)};
      if (p.first == 0) p = pos(&v);
      const std::string from = originOf(&v, file_);
      if (!from.empty()) p = {0, 0};
      // An empty key (`[""]`, `"" = 1`) is named as TOML spells it, not as nothing.
      const std::string name = k.str().empty() ? "\"\"" : std::string(k.str());
      errors_->push_back(
          {from.empty() ? file_ : from, p.first, p.second, dotted(name), "unknown key"});
    }
  }
}

}  // namespace gcmsc::taskfile
