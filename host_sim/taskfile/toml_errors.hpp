// "file:line:column: message" errors of a TOML file read outside the task-file schema (gcmsc-umi's
// sequence files, host_sim's world files): the one base their loaders share.
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace gcmsc::taskfile {

class TomlFileErrors {
 public:
  explicit TomlFileErrors(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] std::string where(const toml::source_region& r) const {
    return file_ + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
  }
  void error(const toml::node& n, const std::string& msg) {
    errors.push_back(where(n.source()) + ": " + msg);
  }
  void error(const std::string& msg) { errors.push_back(file_ + ": " + msg); }
  /// Parses the file into root; false (and the syntax error recorded) if it does not parse.
  bool parse(toml::table& root) {
    try {
      root = toml::parse_file(file_);
      return true;
    } catch (const toml::parse_error& e) {
      errors.push_back(where(e.source()) + ": " + std::string(e.description()));
      return false;
    }
  }
  /// An error at each key of t not in allowed ("<what>: unknown key 'k'"); false if any.
  bool checkKeys(const toml::table& t, const std::set<std::string>& allowed, const char* what) {
    bool ok = true;
    for (auto&& [k, v] : t) {
      if (!allowed.count(std::string(k.str()))) {
        error(v, std::string(what) + ": unknown key '" + std::string(k.str()) + "'");
        ok = false;
      }
    }
    return ok;
  }

  std::vector<std::string> errors;  ///< in the order found

 protected:
  std::string file_;
};

}  // namespace gcmsc::taskfile
