// Errors a task file can produce: each names the file, the line and column (1-based, from
// toml++'s source regions; 0 when the place is unknown), the dotted key and the reason.
#pragma once

#include <string>
#include <vector>

namespace gcmsc::taskfile {

struct Error {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;  ///< dotted path, e.g. "sensor.force.forceGains[3]"; empty for syntax errors
  std::string message;
  /// "file:line:column: key: message" (the form compilers use, so editors can jump to it);
  /// "file: key: message" when the place is unknown (line 0), file then being the path or the
  /// "--set section.key" override the value came from.
  std::string toString() const;
};

using Errors = std::vector<Error>;

}  // namespace gcmsc::taskfile
