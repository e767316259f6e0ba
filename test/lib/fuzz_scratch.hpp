// Shared by the libFuzzer targets of readers that take a file path (world, sequence and
// session-log files): a private scratch directory for the input, and the checks on the errors
// every reader reports.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace gcmsc::fuzz {

/// mkdtemp under $TMPDIR (or /dev/shm, or /tmp), holding tasks -> the tree's tasks/ (a
/// symlink) and the input at a/b/c/NAME: the project's sequence and world files say task_dir =
/// "../../../tasks/paper", which then resolves from the input's directory as from theirs.
/// /dev/shm (memory) before /tmp: every input is a file written and read again, and on a disk
/// file system that is disk traffic the fuzzer would wait for behind every other job.
class Scratch {
 public:
  Scratch() {
    const char* t = std::getenv("TMPDIR");
    const char* dir = t != nullptr && *t != '\0'             ? t
                      : access("/dev/shm", W_OK | X_OK) == 0 ? "/dev/shm"
                                                             : "/tmp";
    std::string tmpl = std::string(dir) + "/gcmsc-fuzz-XXXXXX";
    if (mkdtemp(tmpl.data()) == nullptr) std::abort();
    root_ = tmpl;
    std::filesystem::create_directories(root_ + "/a/b/c");
    std::filesystem::create_directory_symlink(std::string(GCMSC_SOURCE_DIR) + "/tasks",
                                              root_ + "/tasks");
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  /// Writes the input to a/b/c/name (a new file: ext4 writes a file that is truncated and
  /// written again out to disk when it is closed, a new one it need not); its path.
  std::string write(const char* name, const std::uint8_t* data, std::size_t size) const {
    const std::string p = root_ + "/a/b/c/" + name;
    (void)unlink(p.c_str());
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (f == nullptr) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return p;
  }

 private:
  std::string root_;
};

/// True if e is "FILE:LINE:COLUMN: message" or "FILE: message" with a message that is not
/// empty: every error of a reader says where (in the input) and what.
inline bool placedError(const std::string& e, const std::string& file) {
  if (e.compare(0, file.size(), file) != 0) return false;
  std::size_t i = file.size();
  int numbers = 0;
  while (i + 1 < e.size() && e[i] == ':' && e[i + 1] >= '0' && e[i + 1] <= '9') {
    ++i;
    while (i < e.size() && e[i] >= '0' && e[i] <= '9') ++i;
    ++numbers;
  }
  if (numbers != 0 && numbers != 2) return false;
  return e.compare(i, 2, ": ") == 0 && e.size() > i + 2;
}

/// Stops the run with the reason (libFuzzer keeps the input as a crash artifact).
[[noreturn]] inline void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz property violated: %s\n%s\n", what, detail.c_str());
  std::abort();
}

/// The errors of a refused file: at least one, each placedError() at file.
inline void requirePlacedErrors(const std::vector<std::string>& errors, const std::string& file) {
  if (errors.empty()) fail("refused without an error", file);
  for (const auto& e : errors)
    if (!placedError(e, file)) fail("error without place or reason", e);
}

}  // namespace gcmsc::fuzz
