#!/usr/bin/env python3
"""host_sim's own cost against the plant's, from one callgrind.out file of a gcmsc-sim run.

Reads the call graph callgrind writes (self cost per function, inclusive cost per call edge;
functions merged by name across files and objects) and prints the run's instructions, the
inclusive instructions of MuJoCo's mj_step (the plant), the rest of the stack (total - mj_step)
and its ratio to mj_step, and the rest split by part:

  can_rig    CanArmIo::sense + CanArmIo::command (device emulators, simulated buses, CanMaster,
             supervisor), the whole run: enable sequence and settle included
  primitive  Gcmsc::step + Gcmsc::start
  servo      JointServo<6>::step
  executive  Executive::runFrame without its task (servoTask)
  logging    CsvLog (log.csv rows and header), result.json, the progress line's fprintf
  plant      the plant besides mj_step: ArmPlant::tick - mj_step (F/T sensor and amplifier
             models, the weld torque correction)
  setup      SimRunner::Impl::setup without what the parts above count inside it (scene and
             MuJoCo model build, the CAN enable loop's and the settle's own work)
  other      the rest: task file, runner loop, process start and exit

Instruction counts are deterministic; nothing here is wall-clock. Usage:
  hostsim_cost.py CALLGRIND_OUT [--json] [--label NAME]
"""
import argparse
import json
import re
import sys
from collections import defaultdict

# Part -> patterns of function names (a name matches if it contains one of them).
PARTS = {
    "can_rig": ["CanArmIo::sense(", "CanArmIo::command("],
    "primitive": ["gcmsc::Gcmsc::step(", "gcmsc::Gcmsc::start("],
    "servo": ["gcmsc::JointServo<6>::step("],
    "logging": ["gcmsc::sim::CsvLog::", "gcmsc::sim::resultJson(", "gcmsc::sim::writeResult("],
}
MJ_STEP = "mj_step"
ARM_TICK = "gcmsc::sim::ArmPlant::tick("
SETUP = "gcmsc::sim::SimRunner::Impl::setup()"
RUN_FRAME = "gcmsc::board::Executive::runFrame("
SERVO_TASK = "gcmsc::sim::SimRunner::Impl::servoTask("
PROGRESS_CALLER = "gcmsc::sim::SimRunner::Impl::recordCycle("
FPRINTF = "fprintf"

POS = re.compile(r"^([+-]?\d+|\*)(\s|$)")


def parse(path):
    """Returns (total, self_cost{name}, edges{(caller, callee)} of inclusive call costs)."""
    names = {}
    self_cost = defaultdict(int)
    edges = defaultdict(int)
    total = None
    fn = None
    cfn = None
    in_call = False

    def name_of(spec):
        m = re.match(r"\((\d+)\)(?:\s+(.*))?$", spec)
        if not m:
            return spec
        if m.group(2) is not None:
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), spec)

    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            if line.startswith("fn="):
                fn = name_of(line[3:])
                in_call = False
            elif line.startswith("cfn="):
                cfn = name_of(line[4:])
            elif line.startswith("calls="):
                in_call = True
            elif line.startswith("summary:") or line.startswith("totals:"):
                total = int(line.split()[1])
            elif POS.match(line):
                parts = line.split()
                cost = int(parts[1]) if len(parts) > 1 else 0
                if in_call:
                    if cfn != fn:
                        edges[(fn, cfn)] += cost
                    in_call = False
                else:
                    self_cost[fn] += cost
    if total is None:
        total = sum(self_cost.values())
    return total, self_cost, edges


def inclusive(self_cost, edges):
    incl = defaultdict(int, self_cost)
    for (caller, _), cost in edges.items():
        incl[caller] += cost
    return incl


def matching(names, patterns):
    return [n for n in names if any(p in n for p in patterns)]


def analyse(path):
    total, self_cost, edges = parse(path)
    incl = inclusive(self_cost, edges)
    fns = set(self_cost) | {c for _, c in edges}
    mj = sum(incl[n] for n in fns if n == MJ_STEP)
    if mj == 0:
        sys.exit(f"hostsim_cost: no {MJ_STEP} in {path}")
    parts = {}
    part_fns = {}
    for part, pats in PARTS.items():
        part_fns[part] = matching(fns, pats)
        # A part's functions calling each other count once (outgoing edges into the part are
        # subtracted).
        own = sum(incl[n] for n in part_fns[part])
        inner = sum(c for (a, b), c in edges.items() if a in part_fns[part] and b in part_fns[part])
        parts[part] = own - inner
    # The progress line (stderr) is logging too.
    parts["logging"] += sum(
        c for (a, b), c in edges.items() if PROGRESS_CALLER in a and b.startswith(FPRINTF)
    )
    run_frame = sum(incl[n] for n in matching(fns, [RUN_FRAME]))
    task = sum(c for (a, b), c in edges.items() if RUN_FRAME in a and SERVO_TASK in b)
    parts["executive"] = run_frame - task
    arm_tick = sum(incl[n] for n in matching(fns, [ARM_TICK]))
    parts["plant"] = arm_tick - mj
    # setup(): its inclusive cost less what the parts above (and the plant ticks of the settle)
    # count inside it; the callers inside setup are its own steps (inlined or not).
    setup_fns = matching(fns, [SETUP])
    setup_incl = sum(incl[n] for n in setup_fns)
    counted = matching(fns, PARTS["can_rig"] + PARTS["servo"] + [ARM_TICK])
    setup_callers = matching(
        fns,
        [
            "gcmsc::sim::SimRunner::Impl::setup(",
            "gcmsc::sim::SimRunner::Impl::settle(",
            "gcmsc::sim::SimRunner::Impl::connectArm(",
            "gcmsc::sim::SimRunner::Impl::buildScene(",
            "gcmsc::sim::SimRunner::Impl::startExecutive(",
        ],
    )
    inside = sum(c for (a, b), c in edges.items() if a in setup_callers and b in counted)
    parts["setup"] = setup_incl - inside
    rest = total - mj
    parts["other"] = rest - sum(parts.values())
    return {"total": total, "mj_step": mj, "rest": rest, "ratio": rest / mj, "parts": parts}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("callgrind_out", help="a callgrind.out file of one gcmsc-sim run")
    ap.add_argument("--json", action="store_true", help="print JSON instead of the table")
    ap.add_argument("--label", default="", help="name printed with the figures (e.g. the path)")
    a = ap.parse_args()
    r = analyse(a.callgrind_out)
    r["label"] = a.label
    if a.json:
        print(json.dumps(r, indent=2))
        return
    mj = r["mj_step"]
    print(f"{a.label or a.callgrind_out}: total {r['total']:,}  mj_step {mj:,}  "
          f"rest {r['rest']:,}  rest/mj_step {100 * r['ratio']:.1f} %")
    for part, c in r["parts"].items():
        print(f"  {part:<10} {c:>15,}  {100 * c / mj:6.1f} % of mj_step")


if __name__ == "__main__":
    main()
