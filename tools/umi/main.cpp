// gcmsc-umi, the operator station (the paper's User Macro Interface, local site).
//
//   gcmsc-umi check SEQ.toml [--world W.toml]  load, expand macros, apply overrides, validate;
//             with a world file: does every step fit the scene the world has live for it
//   gcmsc-umi simulate SEQ.toml [--plant mujoco|kinematic] [--scene TASK.toml | --world W.toml]
//             [--direct] [--out DIR] [--no-plot]     predicted results before sending: mujoco
//             (default) runs the sequence on host_sim's MuJoCo plant through gcmsc-sim's runner,
//             as gcmsc-sim --remote [--world W.toml] does, with a plot; kinematic runs the real
//             core on host_sim/uplink's ideal kinematic plant (no contact forces)
//   gcmsc-umi send SEQ.toml --remote HOST:PORT --key KEYFILE [--station 1|2] [--log FILE]
//             [--delay S] [--jitter S] [--loss P] [--dup P] [--reorder P] [--seed N]
//             [--outage START:LENGTH] [--timeout S] [--reconnect-wait S] [--bind HOST:PORT]
//             [--quiet] [--time-scale K] [--handover 1|2] [--resend-after-restart]
//             (--handover N: hand control authority over to station N at the end;
//             --resend-after-restart: if the remote restarts (new session epoch), take
//             authority again and re-send from the step cut short; without it: exit 6;
//             --reconnect-wait S: after a link loss, give up (exit 4) unless the remote's
//             stream resumes within S, default the link timeout, max(20 s, 3 round trips))
//             [--predict [--scene TASK.toml | --world W.toml] [--direct] [--out DIR]]   simulate
//             first (as simulate); nothing is sent unless every step is predicted to be accepted
//   gcmsc-umi resend LOG --remote HOST:PORT --key KEYFILE [--all] [send options]
//             send the primitives a session log sent (its logged payloads) again: those the
//             remote accepted (--all: every logged start and queue, refused ones too)
//   gcmsc-umi monitor --remote HOST:PORT --key KEYFILE [--station 1|2] [--log FILE]
//             [--timeout S] [--bind HOST:PORT] [--quiet] [--time-scale K]
//             [--delay S] [--jitter S] [--loss P] [--dup P] [--reorder P] [--seed N]
//             [--outage START:LENGTH] [--reconnect-wait S] (default: keeps monitoring)
//             dual local sites: a console that shows the remote's telemetry without control
//             authority (station 2 by default) and takes operator commands on stdin: request,
//             release [1|2] (release, or hand over), send SEQ.toml, stop, abort, status, quit
//   gcmsc-umi replay LOG [--verify]          print a session log back
//   gcmsc-umi keygen KEYFILE                 a new pre-shared key (64 hex digits)
// Exit codes: 0 ok; 1 a step ended with a result it did not accept; 2 bad arguments or files;
// 3 refused by the remote; 4 timeout (monitor: or the link lost at quit); 5 not available in
// this build; 128 + the signal on SIGINT/SIGTERM (send, monitor: the session log is ended).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "drivers/uplink/sodium_mac.hpp"
#include "host_sim/uplink/port_text.hpp"
#include "tools/umi/mc_cli.hpp"
#include "tools/umi/predict.hpp"
#include "tools/umi/predict_kinematic.hpp"
#include "tools/umi/session.hpp"
#include "tools/umi/sequence.hpp"
#include "tools/umi/session_log.hpp"

namespace {

using namespace gcmsc;

int usage(const char* msg = nullptr) {
  if (msg) std::fprintf(stderr, "gcmsc-umi: %s\n", msg);
  std::fprintf(
      stderr,
      "usage: gcmsc-umi check SEQ.toml [--world WORLD.toml]\n"
      "       gcmsc-umi simulate SEQ.toml [--plant mujoco|kinematic]\n"
      "                 [--scene TASK.toml | --world WORLD.toml] [--direct] [--out DIR] "
      "[--no-plot]\n"
      "       gcmsc-umi send SEQ.toml --remote HOST:PORT --key KEYFILE [--station 1|2]\n"
      "                 [--log FILE] [--delay S] [--jitter S] [--loss P] [--dup P]\n"
      "                 [--reorder P] [--seed N] [--outage START:LENGTH] [--timeout S]\n"
      "                 [--reconnect-wait S] [--bind HOST:PORT] [--quiet]\n"
      "                 [--time-scale K] [--handover 1|2] [--resend-after-restart]\n"
      "                 [--predict [--scene TASK.toml | --world WORLD.toml] [--direct] [--out "
      "DIR]]\n"
      "       gcmsc-umi resend LOG --remote HOST:PORT --key KEYFILE [--all] [send options]\n"
      "       gcmsc-umi monitor --remote HOST:PORT --key KEYFILE [--station 1|2] [--log FILE]\n"
      "                 [--timeout S] [--bind HOST:PORT] [--quiet] [--time-scale K]\n"
      "                 [--delay S] [--jitter S] [--loss P] [--dup P] [--reorder P] [--seed N]\n"
      "                 [--outage START:LENGTH] [--reconnect-wait S]\n"
      "                 (stdin: request | release [1|2] | send SEQ.toml | stop | abort |\n"
      "                  status | quit)\n"
      "       gcmsc-umi replay LOG [--verify]\n"
      "       gcmsc-umi keygen KEYFILE\n"
      "       gcmsc-umi simulate SEQ.toml --samples N --uncertainty FILE [--seed S] [--jobs J]\n"
      "                 [--out DIR] [--sample K] [--range A:B] [--scene|--world ...] [--direct]\n"
      "                 Monte-Carlo prediction (gcmsc-umi simulate --samples 1 --help)\n"
      "       gcmsc-umi send ... --require-success P --uncertainty FILE [--samples N]\n"
      "                 [--jobs J] [--mc-seed S] [--mc-out DIR]   refuse to send unless the\n"
      "                 campaign's 95 %% Wilson lower bound is at least P\n"
      "       gcmsc-umi campaign submit SEQ.toml --samples N --uncertainty FILE ... --slurm\n"
      "       gcmsc-umi campaign collect DIR      (gcmsc-umi campaign --help)\n");
  return 2;
}

bool number(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return end != s && *end == '\0';
}

int load(const std::string& path, umi::Sequence& seq) {
  const auto r = umi::loadSequence(path);
  if (!r.ok) {
    std::fprintf(stderr, "%s", r.errorText().c_str());
    std::fprintf(stderr, "gcmsc-umi: %s: %zu error(s); nothing simulated or sent\n", path.c_str(),
                 r.errors.size());
    return 2;
  }
  seq = r.sequence;
  return 0;
}

void printSequence(const umi::Sequence& seq) {
  std::printf("sequence '%s' (%s): %zu steps\n", seq.name.c_str(), seq.file.c_str(),
              seq.steps.size());
  int i = 0;
  for (const auto& s : seq.steps) {
    if (s.is_gripper) {
      std::printf(
          "  %2d %-32s gripper %s width=%.1f mm force=%.1f N speed=%.1f mm/s "
          "timeout=%.0f ms  accept=%s\n",
          ++i, s.label.c_str(), toString(s.grip.op), 1e3 * s.grip.width_m, s.grip.force_limit_n,
          1e3 * s.grip.speed_m_s, 1e3 * s.grip.timeout_s, umi::stepAcceptNames(s).c_str());
      continue;
    }
    std::printf("  %2d %-32s %s  env=%s  accept=%s\n", ++i, s.label.c_str(), s.task_path.c_str(),
                s.scene.env.c_str(), umi::acceptNames(s.accept_mask).c_str());
    for (const auto& o : s.overrides) std::printf("       override %s\n", o.c_str());
  }
}

// gcmsc-umi keygen KEYFILE
int keygen(int argc, char** argv) {
  if (argc != 3) return usage("keygen needs exactly one KEYFILE");
  struct stat sb;
  if (stat(argv[2], &sb) == 0) {
    std::fprintf(stderr, "gcmsc-umi: %s exists; not overwritten\n", argv[2]);
    return 2;
  }
  if (!uplink::sodiumInit()) return 2;
  std::ofstream f(argv[2]);
  if (!f) {
    std::fprintf(stderr, "gcmsc-umi: cannot write %s\n", argv[2]);
    return 2;
  }
  f << uplink::host::toHex(uplink::randomKey()) << "\n";
  chmod(argv[2], 0600);
  std::printf("wrote %s (share it with the remote site over a trusted channel)\n", argv[2]);
  return 0;
}

// gcmsc-umi monitor [station options]
int monitor(int argc, char** argv) {
  umi::SendOptions opt;
  opt.station = uplink::kStation2;
  opt.timeout = 1e9;  // an operator's console: until quit
  // ... through link losses too, unless --reconnect-wait S (runConsole, session.hpp).
  opt.reconnect_wait = std::numeric_limits<double>::infinity();
  for (int i = 2; i < argc; ++i) {
    const int r = umi::parseStationOption(argc, argv, i, opt);
    if (r < 0) return 2;
    if (r == 0) return usage((std::string("unexpected argument ") + argv[i]).c_str());
  }
  if (opt.key_file.empty()) return usage("monitor needs --key KEYFILE");
  return umi::runConsole(opt);
}

// gcmsc-umi replay LOG [--verify]
int replay(const std::string& file, int argc, char** argv) {
  bool verify = false;
  for (int i = 3; i < argc; ++i) {
    if (std::string(argv[i]) == "--verify")
      verify = true;
    else
      return usage((std::string("unexpected argument ") + argv[i]).c_str());
  }
  return umi::replayLog(file, verify);
}

// gcmsc-umi check SEQ.toml [--world W.toml]
int check(const std::string& file, int argc, char** argv) {
  std::string world;
  if (argc == 5 && std::string(argv[3]) == "--world")
    world = argv[4];
  else if (argc != 3)
    return usage("check takes the sequence file and optionally --world WORLD.toml");
  umi::Sequence seq;
  if (const int rc = load(file, seq)) return rc;
  printSequence(seq);
  std::printf("ok: every step's parameter set is valid\n");
  if (!world.empty()) return umi::checkWorld(seq, world);
  return 0;
}

// gcmsc-umi simulate SEQ.toml [--plant mujoco|kinematic] [prediction options]
int simulate(const std::string& file, int argc, char** argv) {
  std::string plant = "mujoco";
  umi::PredictOptions po;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--plant" && i + 1 < argc)
      plant = argv[++i];
    else if (a == "--scene" && i + 1 < argc)
      po.scene_file = argv[++i];
    else if (a == "--world" && i + 1 < argc)
      po.world_file = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      po.out_dir = argv[++i];
    else if (a == "--direct")
      po.direct = true;
    else if (a == "--no-plot")
      po.plot = false;
    else
      return usage((std::string("unexpected argument ") + a).c_str());
  }
  if (plant != "mujoco" && plant != "kinematic") return usage("--plant is mujoco or kinematic");
  if (plant == "kinematic" &&
      (!po.scene_file.empty() || !po.world_file.empty() || !po.out_dir.empty() || po.direct))
    return usage("--scene, --world, --out and --direct are for --plant mujoco");
  if (!po.scene_file.empty() && !po.world_file.empty())
    return usage("--scene or --world, not both");
  umi::Sequence seq;
  if (const int rc = load(file, seq)) return rc;
  printSequence(seq);
  if (plant == "mujoco") return umi::simulateMujoco(seq, po);
  return umi::simulateKinematic(seq);
}

struct SendArgs {
  umi::SendOptions opt;
  umi::RequireSuccess rq;   ///< send --require-success P
  bool predict = false;     ///< send --predict
  bool resend_all = false;  ///< resend --all
  umi::PredictOptions po;
};

// The arguments of send and resend after the file; 0 if they are all good, else the exit code.
int parseSendArgs(const std::string& cmd, int argc, char** argv, SendArgs& s) {
  for (int i = 3; i < argc; ++i) {
    const int r = umi::parseStationOption(argc, argv, i, s.opt);
    if (r < 0) return 2;
    if (r > 0) continue;
    const std::string a = argv[i];
    auto val = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "gcmsc-umi: %s needs a value\n", what);
        return nullptr;
      }
      return argv[++i];
    };
    double x = 0;
    const char* v = nullptr;
    if (a == "--handover") {
      if (!(v = val("--handover"))) return 2;
      if (!number(v, x) || (x != 1 && x != 2)) return usage("--handover is 1 or 2");
      s.opt.handover = static_cast<std::uint8_t>(x);
    } else if (a == "--resend-after-restart") {
      s.opt.resend_after_restart = true;
    } else if (a == "--all" && cmd == "resend") {
      s.resend_all = true;
    } else if (a == "--predict" && cmd == "send") {
      s.predict = true;
    } else if (a == "--require-success" && cmd == "send") {
      if (!(v = val("--require-success"))) return 2;
      if (!number(v, x) || !(x >= 0 && x <= 1)) return usage("--require-success is 0 .. 1");
      s.rq.p = x;
    } else if (a == "--samples" && cmd == "send") {
      if (!(v = val("--samples"))) return 2;
      if (!number(v, x) || !(x >= 1 && x <= 1e7) || x != std::floor(x))
        return usage("--samples is a whole number >= 1");
      s.rq.samples = static_cast<int>(x);
    } else if (a == "--jobs" && cmd == "send") {
      if (!(v = val("--jobs"))) return 2;
      if (!number(v, x) || !(x >= 1 && x <= 1024) || x != std::floor(x))
        return usage("--jobs is a whole number 1 .. 1024");
      s.rq.jobs = static_cast<int>(x);
    } else if (a == "--uncertainty" && cmd == "send") {
      if (!(v = val("--uncertainty"))) return 2;
      s.rq.uncertainty = v;
    } else if (a == "--mc-seed" && cmd == "send") {
      if (!(v = val("--mc-seed"))) return 2;
      if (!number(v, x) || !(x >= 0 && x < 9e15) || x != std::floor(x))
        return usage("--mc-seed is a whole number >= 0");
      s.rq.seed = static_cast<std::uint64_t>(x);
    } else if (a == "--mc-out" && cmd == "send") {
      if (!(v = val("--mc-out"))) return 2;
      s.rq.out = v;
    } else if (a == "--scene" && cmd == "send") {
      if (!(v = val("--scene"))) return 2;
      s.po.scene_file = v;
    } else if (a == "--world" && cmd == "send") {
      if (!(v = val("--world"))) return 2;
      s.po.world_file = v;
    } else if (a == "--direct" && cmd == "send") {
      s.po.direct = true;
    } else if (a == "--out" && cmd == "send") {
      if (!(v = val("--out"))) return 2;
      s.po.out_dir = v;
    } else {
      return usage((std::string("unexpected argument ") + a).c_str());
    }
  }
  if (s.opt.key_file.empty()) return usage("send needs --key KEYFILE");
  if (s.opt.handover == s.opt.station) return usage("--handover names the other station");
  const bool mc = !s.rq.uncertainty.empty() || !s.rq.out.empty() || s.rq.jobs > 0;
  if (s.rq.p < 0 && mc)
    return usage("--uncertainty, --jobs and --mc-out go with --require-success");
  if (s.rq.p >= 0 && s.rq.uncertainty.empty())
    return usage("--require-success needs --uncertainty FILE");
  return 0;
}

// The commands of a saved session, as they were logged, to a remote again. By default only the
// starts and queues the remote accepted (--all: every logged one).
int resend(const std::string& file, const SendArgs& s) {
  std::string err;
  std::vector<std::string> skipped;
  umi::Sequence seq;
  const bool loaded = umi::loadLoggedSequence(file, s.resend_all, seq, skipped, err);
  for (const auto& k : skipped) std::printf("resend: not re-sent: %s\n", k.c_str());
  if (!loaded) {
    std::fprintf(stderr, "gcmsc-umi: %s; nothing sent\n", err.c_str());
    return 2;
  }
  printSequence(seq);
  return umi::sendSequence(seq, s.opt);
}

// gcmsc-umi send SEQ.toml: with --predict, only a sequence whose every step is predicted to end
// with an accepted result is sent.
int sendFile(const std::string& file, const SendArgs& s) {
  umi::Sequence seq;
  if (const int rc = load(file, seq)) return rc;
  const umi::PredictOptions& po = s.po;
  if (!s.predict && s.rq.p < 0 &&
      (!po.scene_file.empty() || !po.world_file.empty() || po.direct || !po.out_dir.empty()))
    return usage("--scene, --world, --direct and --out go with --predict or --require-success");
  if (!po.scene_file.empty() && !po.world_file.empty())
    return usage("--scene or --world, not both");
  if (s.predict) {
    printSequence(seq);
    if (const int rc = umi::simulateMujoco(seq, po)) {
      std::fprintf(stderr,
                   "gcmsc-umi send --predict: the prediction did not end with every step "
                   "accepted (exit %d); nothing sent\n",
                   rc);
      return rc;
    }
  }
  if (s.rq.p >= 0) {
    if (const int rc = umi::requireSuccess(s.rq, file, po)) return rc;
  }
  return umi::sendSequence(seq, s.opt);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help") {
    usage();
    return 0;
  }
  if (cmd == "keygen") return keygen(argc, argv);
  if (cmd == "monitor") return monitor(argc, argv);
  if (cmd == "campaign") return umi::campaignCommand(argc, argv);
  if (cmd == "simulate" && umi::isMonteCarloSimulate(argc, argv))
    return umi::monteCarloSimulate(argc, argv);
  if (argc < 3) return usage("missing file argument");
  const std::string file = argv[2];
  if (cmd == "replay") return replay(file, argc, argv);
  if (cmd == "check") return check(file, argc, argv);
  if (cmd == "simulate") return simulate(file, argc, argv);
  if (cmd == "send" || cmd == "resend") {
    SendArgs s;
    if (const int rc = parseSendArgs(cmd, argc, argv, s)) return rc;
    return cmd == "resend" ? resend(file, s) : sendFile(file, s);
  }
  return usage((std::string("unknown command ") + cmd).c_str());
}
