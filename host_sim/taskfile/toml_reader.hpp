// A strict reader over one toml++ table (private to the taskfile library; no toml++ type
// leaves it). Every getter marks its key as used, checks the type and the range and records an
// Error at the value's source line; finish() reports every key that no getter asked for.
// Values come back in the file's units: the caller converts each one to SI exactly once
// (units.hpp).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "host_sim/taskfile/diagnostics.hpp"

namespace gcmsc::taskfile {

/// Closed interval [lo, hi]; open_lo excludes lo (for "strictly positive").
struct Range {
  double lo;
  double hi;
  bool open_lo = false;
  const char* unit = "";
  bool contains(double v) const { return (open_lo ? v > lo : v >= lo) && v <= hi; }
  std::string describe() const;
};
Range anyFinite(const char* unit);
Range nonNegative(const char* unit);
Range positive(const char* unit);
Range between(double lo, double hi, const char* unit);

enum class Need { kRequired, kOptional };

/// Where each key was found, so that errors raised after conversion (validate()) can still
/// name the line.
struct SourceMap {
  std::string file;
  std::map<std::string, std::pair<int, int>> where;  ///< dotted key -> (line, column)
  /// dotted key -> where its value came from, for values not from `file` (a --set override)
  std::map<std::string, std::string> origin;
  std::pair<int, int> find(const std::string& key) const;
  /// The source of key (or of the longest recorded prefix of it): origin's entry, else file.
  std::string fileOf(const std::string& key) const;
};

/// The rotation+translation of a transform key in file units, before conversion.
struct RawTransform {
  std::array<double, 3> translation_mm{0, 0, 0};
  /// Either rpy_deg (roll about x, pitch about y, yaw about z; R = Rz(yaw) Ry(pitch) Rx(roll))
  /// or axis + angle_deg; both forms are reduced to axis-angle here.
  std::array<double, 3> axis{0, 0, 1};
  double angle_deg = 0.0;
  std::array<double, 3> rpy_deg{0, 0, 0};
  bool has_rpy = false;
};

class Section {
 public:
  /// t may be null (an absent optional section): every getter then sees missing keys.
  Section(const toml::table* t, std::string path, std::string file, Errors& errors, SourceMap& map,
          std::pair<int, int> where);

  bool present() const { return table_ != nullptr; }
  const std::string& path() const { return path_; }

  std::optional<double> number(std::string_view key, Need need, const Range& r);
  std::optional<long long> integer(std::string_view key, Need need, long long lo, long long hi);
  std::optional<bool> boolean(std::string_view key, Need need);
  std::optional<std::string> string(std::string_view key, Need need,
                                    const std::vector<std::string>& allowed = {});
  /// An array of exactly n numbers, each in r (or in per_element[i] if given).
  bool numbers(std::string_view key, Need need, int n, const Range& r, double* out,
               const std::vector<Range>& per_element = {});
  /// A selection vector: exactly n integers, each 0 or 1.
  bool selection(std::string_view key, Need need, int n, bool* out);
  /// An array of strings, each from allowed, no repeats.
  std::optional<std::vector<std::string>> names(std::string_view key, Need need,
                                                const std::vector<std::string>& allowed);
  /// A transform written as an inline table { translation_mm = [..], rpy_deg = [..] } or
  /// { translation_mm = [..], axis = [..], angle_deg = .. }. A `relative` key inside is an
  /// error that names the extension key trTnDestRelative.
  std::optional<RawTransform> transform(std::string_view key, Need need);
  /// A sub-table (a [a.b] section or an inline table).
  Section table(std::string_view key, Need need);
  /// An array of tables ([[a.b]] or [ {..}, {..} ]): one Section each.
  std::vector<Section> tables(std::string_view key, Need need);

  /// The keys of this table in file order (empty when absent).
  std::vector<std::string> keys() const;

  /// Unknown keys in this table become errors. Call once, after every getter.
  void finish();

  /// Records an error at key (or at the table when key is empty).
  void error(std::string_view key, const std::string& message);
  std::pair<int, int> where(std::string_view key) const;
  /// The source key's value came from: the task file, or the name of a --set override.
  std::string fileOf(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key, Need need);
  void errorAt(const toml::node* n, const std::string& key, const std::string& message);
  std::string dotted(std::string_view key) const;
  bool readNumber(const toml::node* n, const std::string& key, const Range& r, double& out);

  const toml::table* table_;
  std::string path_;
  std::string file_;
  Errors* errors_;
  SourceMap* map_;
  std::pair<int, int> where_;
  std::set<std::string, std::less<>> used_;
};

}  // namespace gcmsc::taskfile
