// "file:line:column: message" errors of a TOML file read outside the task-file schema (gcmsc-umi's
// sequence files, host_sim's world files): the one base their loaders share.
#pragma once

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

  std::vector<std::string> errors;  ///< in the order found

 protected:
  std::string file_;
};

}  // namespace gcmsc::taskfile
