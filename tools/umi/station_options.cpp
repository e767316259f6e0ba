// The options of one station's session (station_options.hpp).
#include "tools/umi/station_options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace gcmsc::umi {
namespace {

// --outage START:LENGTH: the emulated link carries nothing sent in that interval. 1 or -1.
int parseOutage(const char* v, SendOptions& opt) {
  char* end = nullptr;
  const double t0 = std::strtod(v, &end);
  const bool colon = end != v && *end == ':';
  char* end2 = nullptr;
  const double len = colon ? std::strtod(end + 1, &end2) : 0;
  if (!colon || end2 == end + 1 || *end2 != '\0' || !(t0 >= 0) || !(len > 0) ||
      !std::isfinite(t0) || !std::isfinite(len)) {
    std::fprintf(stderr,
                 "gcmsc-umi: --outage is START:LENGTH in seconds (START >= 0, LENGTH > 0), "
                 "not '%s'\n",
                 v);
    return -1;
  }
  opt.emu.outage_start = t0;
  opt.emu.outage_length = len;
  return 1;
}

// Option a with the number x. 1, or -1 if x is out of its range.
int setNumber(const std::string& a, double x, SendOptions& opt) {
  if (a == "--station") {
    if (x != 1 && x != 2) {
      std::fprintf(stderr, "gcmsc-umi: --station is 1 or 2\n");
      return -1;
    }
    opt.station = static_cast<std::uint8_t>(x);
  } else if (a == "--delay") {
    opt.emu.delay = x;
  } else if (a == "--jitter") {
    opt.emu.jitter = x;
  } else if (a == "--loss") {
    opt.emu.loss = x;
  } else if (a == "--dup") {
    opt.emu.dup = x;
  } else if (a == "--reorder") {
    opt.emu.reorder = x;
  } else if (a == "--seed") {
    if (!(x >= 0) || x != std::floor(x)) {
      std::fprintf(stderr, "gcmsc-umi: --seed is a whole number >= 0\n");
      return -1;
    }
    opt.emu.seed = static_cast<std::uint64_t>(x);
  } else if (a == "--timeout") {
    opt.timeout = x;
  } else if (a == "--reconnect-wait") {
    if (!(x >= 0)) {
      std::fprintf(stderr,
                   "gcmsc-umi: --reconnect-wait is a number of seconds >= 0 (inf: never)\n");
      return -1;
    }
    opt.reconnect_wait = x;
  } else {  // --time-scale
    if (!(x > 0)) {
      std::fprintf(stderr, "gcmsc-umi: --time-scale must be > 0\n");
      return -1;
    }
    opt.time_scale = x;
  }
  return 1;
}

}  // namespace

int parseStationOption(int argc, char** argv, int& i, SendOptions& opt) {
  const std::string a = argv[i];
  static const char* const kOptions[] = {
      "--remote", "--bind",    "--key",        "--log",    "--station",
      "--delay",  "--jitter",  "--loss",       "--dup",    "--reorder",
      "--seed",   "--timeout", "--time-scale", "--outage", "--reconnect-wait"};
  if (a == "--quiet") {
    opt.quiet = true;
    return 1;
  }
  bool known = false;
  for (const char* o : kOptions) known = known || a == o;
  if (!known) return 0;
  if (i + 1 >= argc) {
    std::fprintf(stderr, "gcmsc-umi: %s needs a value\n", a.c_str());
    return -1;
  }
  const char* v = argv[++i];
  std::string* text = a == "--remote" ? &opt.remote
                      : a == "--bind" ? &opt.bind
                      : a == "--key"  ? &opt.key_file
                      : a == "--log"  ? &opt.log_file
                                      : nullptr;
  if (text != nullptr) {
    *text = v;
    return 1;
  }
  if (a == "--outage") return parseOutage(v, opt);
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0') {
    std::fprintf(stderr, "gcmsc-umi: %s: not a number: '%s'\n", a.c_str(), v);
    return -1;
  }
  return setNumber(a, x, opt);
}

}  // namespace gcmsc::umi
