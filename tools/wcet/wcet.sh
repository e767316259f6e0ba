#!/usr/bin/env bash
# WCET harness (make wcet): per-task instruction counts of the Cortex-M7 firmware on
# qemu-system-arm -M mps2-an500 with -icount shift=0,sleep=off (1 instruction = 1 ns of virtual
# time; the executive's SysTick time source then counts instructions with a resolution of one
# SysTick count = 40 instructions), run twice to show the counts repeat exactly; worst-case stack
# per task from the ELF's call graph (tools/wcet/stack.py, -fstack-usage files for dynamic
# frames). Host execution-time distributions of every task (gcmsc-wcet-host: every paper task's
# parameter set and the worst paths, plain / under CPU stress / under stress with SCHED_FIFO):
# REPORTED, NEVER ASSERTED. Writes $B/wcet/report.md and report.json. Instruction counts are
# INSTRUCTIONS, NOT CYCLES.
#   wcet.sh BUILD_ROOT   (exit 1 if the counts differ between runs or the stack check fails)
# Environment: WCET_HOST_FRAMES (1000 frames of 1 ms per scenario and condition),
# WCET_HOST_CONDITIONS (plain,stress,fifo), WCET_HOST=0 skips the host part.
set -euo pipefail
B=${1:-${GCMSC_BUILD:-build}}
elf=$B/cortex-m7/bin/gcmsc-fw-selftest.elf
out=$B/wcet
mkdir -p "$out"
[ -f "$elf" ] || { echo "wcet: no $elf (make firmware)" >&2; exit 2; }
run() {
  timeout 60 qemu-system-arm -M mps2-an500 -nographic -semihosting -monitor none \
    -icount shift=0,sleep=off -kernel "$elf" </dev/null 2>&1
}
r1=$(run) || { echo "$r1"; echo "wcet: firmware self-test failed" >&2; exit 1; }
r2=$(run) || { echo "$r2"; echo "wcet: firmware self-test failed" >&2; exit 1; }
repeat=yes
[ "$(grep -E '^(task|frame)' <<<"$r1")" = "$(grep -E '^(task|frame)' <<<"$r2")" ] || repeat=no
printf '%s\n' "$r1" >"$out/cm7-run.txt"
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
host_bin=$B/host/bin/gcmsc-wcet-host
if [ "${WCET_HOST:-1}" != 0 ]; then
  [ -x "$host_bin" ] || { echo "wcet: no $host_bin (make wcet builds it)" >&2; exit 2; }
  echo "wcet: host timing (${WCET_HOST_FRAMES:-1000} frames x $(ls "$root"/tasks/paper/*.toml | wc -l) paper tasks + 2 worst paths x ${WCET_HOST_CONDITIONS:-plain,stress,fifo})" >&2
  "$host_bin" --frames "${WCET_HOST_FRAMES:-1000}" --conditions "${WCET_HOST_CONDITIONS:-plain,stress,fifo}" \
    "$root"/tasks/paper/*.toml >"$out/host.json" 2>"$out/host.log" || { cat "$out/host.log"; echo "wcet: host timing failed" >&2; exit 1; }
else
  rm -f "$out/host.json"
fi
# aarch64: gcmsc-wcet-a64 under qemu-aarch64 with the instruction-count plugin, each scenario
# alone (its own maximum), the first twice (repeatability).
a64=$B/aarch64/bin/gcmsc-wcet-a64
plugin=$B/host/lib/gcmsc_insn_plugin.so
[ -f "$a64" ] && [ -f "$plugin" ] || { echo "wcet: no $a64 or $plugin (make wcet builds them)" >&2; exit 2; }
marks=""
for m in b_servo e_servo b_cart e_cart b_frame e_frame; do
  a=$(aarch64-linux-gnu-nm "$a64" | awk -v n="gcmsc_wcet_$m" '$3 == n {print $1}')
  [ -n "$a" ] || { echo "wcet: marker gcmsc_wcet_$m not in $a64" >&2; exit 2; }
  marks+="${marks:+:}$a"
done
a64run() { timeout 120 qemu-aarch64 -plugin "$plugin,marks=$marks" -d plugin "$a64" only "$1" 2>&1; }
names=$(timeout 300 qemu-aarch64 "$a64" | awk '/^scenario /{print $2}')
[ -n "$names" ] || { echo "wcet: $a64 listed no scenario" >&2; exit 1; }
: >"$out/a64-run.txt"
a64_repeat=yes
for n in $names; do
  r=$(a64run "$n") || { echo "$r"; echo "wcet: aarch64 run of $n failed" >&2; exit 1; }
  printf '== %s\n%s\n' "$n" "$r" >>"$out/a64-run.txt"
  if [ "$n" = worst_path ]; then
    [ "$(grep '^insn' <<<"$r")" = "$(a64run "$n" | grep '^insn')" ] || a64_repeat=no
  fi
done
stack_rc=0
python3 "$here/stack.py" arm-none-eabi-objdump "$elf" "$B/cortex-m7/obj" \
  'servoTask\(void\*\)$' 'cartesianTask\(void\*\)$' 'countTask\(void\*\)$' \
  'Executive::runFrame\(' 'watchdogTick\(' '^main$=>Executive::runFrame\(' >"$out/stack.json" || stack_rc=$?
python3 - "$out" "$repeat" "$stack_rc" "$a64_repeat" <<'PY'
import json, os, re, sys
out, repeat, stack_rc = sys.argv[1], sys.argv[2] == "yes", int(sys.argv[3])
a64_repeat = sys.argv[4] == "yes"
a64 = []
for block in open(f"{out}/a64-run.txt").read().split("== ")[1:]:
    name = block.split("\n", 1)[0].strip()
    pairs = {int(m.group(1)): {"n": int(m.group(2)), "min": int(m.group(3)), "max": int(m.group(4)),
                               "mean": int(m.group(5)) // max(1, int(m.group(2)))}
             for m in re.finditer(r"^insn pair (\d+) n (\d+) min (\d+) max (\d+) total (\d+)", block, re.M)}
    sc = re.search(r"^scenario \S+ frames (\d+) restarts (\d+) start_failures (\d+)", block, re.M)
    src = re.search(r"^source \S+: (.*)$", block, re.M)
    a64.append({"scenario": name, "source": src.group(1) if src else None,
                "servo": pairs.get(0), "cartesian": pairs.get(1), "frame": pairs.get(2),
                "not_started": "not_started" in block,
                "restarts": int(sc.group(2)) if sc else None,
                "start_failures": int(sc.group(3)) if sc else None})
def a64max(key):
    return max((s[key]["max"] for s in a64 if s.get(key)), default=None)
host = json.load(open(f"{out}/host.json")) if os.path.exists(f"{out}/host.json") else None
run = open(f"{out}/cm7-run.txt").read()
stack = json.load(open(f"{out}/stack.json"))
roots = stack["roots"]
def st(rx):
    return roots.get(rx, {}).get("stack_bytes")
task_root = {"servo": r"servoTask\(void\*\)$", "cartesian": r"cartesianTask\(void\*\)$",
             "command": r"countTask\(void\*\)$", "telemetry": r"countTask\(void\*\)$",
             "housekeeping": r"countTask\(void\*\)$"}
# The dispatch base under every task: the worst path from main down to Executive::runFrame
# (its own frame included; the task is called from there through a pointer); the SysTick interrupt on top: its handler path + 8-word basic and 18-word FP
# exception frame (104 B).
base = st(r"^main$=>Executive::runFrame\(") or 0
isr = (st(r"watchdogTick\(") or 0) + 104
tasks = []
for m in re.finditer(r"^task (\S+) runs (\d+) budget_ns (\d+) max_ns (\d+) mean_ns (\d+) "
                     r"overruns (\d+) deadline_misses (\d+)", run, re.M):
    name = m.group(1)
    s = st(task_root.get(name, ""))
    tasks.append({"task": name, "runs": int(m.group(2)), "budget_ns": int(m.group(3)),
                  "max_instructions_cm7": int(m.group(4)), "mean_instructions_cm7": int(m.group(5)),
                  "overruns": int(m.group(6)), "deadline_misses": int(m.group(7)),
                  "stack_bytes_task": s,
                  "stack_bytes_worst_total": None if s is None else base + s + isr})
frame = int(re.search(r"^frame: max busy ns (\d+)", run, re.M).group(1))
# The firmware self-test's Cartesian task runs the scenario gcmsc-wcet-a64 calls worst_path.
fw_scenario = next((s["source"] for s in a64 if s["scenario"] == "worst_path"), None)
rep = {"isa": "Cortex-M7 (armv7e-m, qemu mps2-an500, -icount shift=0)",
       "scenario": fw_scenario,
       "unit": "instructions (not cycles); resolution 40 instructions (one SysTick count)",
       "counts_repeat_exactly": repeat, "worst_frame_instructions_cm7": frame,
       "stack_check_ok": stack["ok"] and stack_rc == 0,
       "stack_dispatch_base_bytes": base, "stack_isr_bytes": isr, "tasks": tasks,
       "stack": stack, "host_timing": host,
       "aarch64": {"isa": "aarch64 (qemu-aarch64 7.2 user mode, TCG plugin tools/wcet/insn_plugin.c)",
                   "unit": "instructions (not cycles), exact per translated block",
                   "counts_repeat_exactly": a64_repeat, "scenarios": a64,
                   "worst_frame_instructions": a64max("frame"),
                   "max_servo_instructions": a64max("servo"),
                   "max_cartesian_instructions": a64max("cartesian")}}
for t in tasks:
    if t["task"] in ("servo", "cartesian"):
        t["max_instructions_a64"] = a64max(t["task"])
# Per task: budget, host maximum (worst condition), instruction maximum, stack.
for t in tasks:
    if host:
        mx = [c["all_scenarios"].get(t["task"]) for c in host["conditions"]]
        t["host_max_ns"] = max((m["max_ns"] for m in mx if m), default=None)
        t["host_max_ns_by_condition"] = {c["condition"]: (c["all_scenarios"].get(t["task"]) or {}).get("max_ns")
                                         for c in host["conditions"]}
json.dump(rep, open(f"{out}/report.json", "w"), indent=1)
with open(f"{out}/report.md", "w") as f:
    f.write("# WCET report (instruction counts, not cycles)\n\n")
    f.write("Cortex-M7 firmware self-test on qemu-system-arm -M mps2-an500 with "
            "`-icount shift=0,sleep=off`: 1 instruction = 1 ns of virtual time, counted by "
            "SysTick (resolution 40 instructions). Scenario: servo (JointServo, gravity) + "
            f"Gcmsc::step on **{fw_scenario}** (every source and monitor on; the parameter set "
            "of BM_GcmscStep_AllSources), 200 frames at 1 ms, in the card's frame plan "
            "(executive/frame_plan.hpp).\n\n")
    f.write(f"- counts repeat exactly over two runs: **{'yes' if repeat else 'NO'}**\n")
    f.write(f"- worst 1 ms frame: **{frame} instructions** (all tasks of the frame)\n")
    f.write(f"- stack check (no recursion, no unbounded frame): "
            f"**{'ok' if rep['stack_check_ok'] else 'FAILED'}**; dispatch base {base} B, "
            f"SysTick interrupt {isr} B\n\n")
    f.write("| task | budget [ns] | max instr. (CM7) | mean instr. | overruns | stack task [B] "
            "| stack worst total [B] |\n|---|---|---|---|---|---|---|\n")
    for t in tasks:
        f.write(f"| {t['task']} | {t['budget_ns']} | {t['max_instructions_cm7']} | "
                f"{t['mean_instructions_cm7']} | {t['overruns']} | {t['stack_bytes_task']} | "
                f"{t['stack_bytes_worst_total']} |\n")
    A = rep["aarch64"]
    f.write("\n## aarch64 instruction counts (instructions, not cycles)\n\n"
            "gcmsc-wcet-a64 (the executive and core, static aarch64, -O2) under qemu-aarch64 with the "
            "TCG plugin tools/wcet/insn_plugin.c: instructions between marker functions around the "
            "card's servo and Cartesian bodies (executive/arm_tasks.hpp) and each whole frame "
            "(Executive::runFrame) of the card's frame plan, 200 frames "
            "per scenario, each scenario in its own run. Exact (per translated block), not cycles; "
            "no cache or pipeline model.\n\n")
    f.write(f"- counts repeat exactly over two runs: **{'yes' if A['counts_repeat_exactly'] else 'NO'}**\n")
    f.write(f"- worst 1 ms frame over all scenarios: **{A['worst_frame_instructions']} instructions**\n\n")
    ns = [sc["scenario"] for sc in A["scenarios"] if sc["not_started"]]
    if ns:
        f.write(f"- not measured (start() refused the set from each of the 5 start postures tried; "
                f"their scenes' start poses are host_sim's): {', '.join(ns)}\n\n")
    f.write("| scenario | source | servo max | cartesian max | cartesian mean | frame max | restarts |\n"
            "|---|---|---|---|---|---|---|\n")
    for sc in A["scenarios"]:
        if sc["not_started"]: continue
        f.write(f"| {sc['scenario']} | {sc['source']} | {(sc['servo'] or {}).get('max')} | "
                f"{(sc['cartesian'] or {}).get('max')} | {(sc['cartesian'] or {}).get('mean')} | "
                f"{(sc['frame'] or {}).get('max')} | {sc['restarts']} |\n")
    f.write("\nThe aarch64 stack is not analysed (stack.py reads Thumb-2 call graphs); the 8 KiB "
            "budget is checked on the Cortex-M7 image.\n")
    if host:
        f.write("\n## Host execution times (reported, never asserted)\n\n")
        f.write(f"gcmsc-wcet-host: the executive's host build runs gcmsc-board's frame plan and "
                f"servo and Cartesian bodies for "
                f"{host['frames_per_run']} frames of 1 ms (clock_nanosleep; the executive sees nominal "
                f"time so that a late wake-up does not stop the run) per scenario: every "
                f"paper task's parameter set (tasks/paper/*.toml) on a perfect plant with scripted "
                f"sensors, and the worst paths: worst_path ({fw_scenario}) and worst_path_singular "
                f"(the same with the wrist 0.03 rad from its singularity, position monitor 1 mm "
                f"above the motion). Stress: "
                f"{host['stress_threads']} spinning threads over 4 MiB each. A shared non-RT VM: "
                f"these figures guarantee nothing.\n\n")
        for c in host["conditions"]:
            f.write(f"### {c['condition']} ({c['sched']})\n\n| task | n | min [ns] | median | p99 | "
                    "p99.9 | max | histogram (<250 ns, doubling bins to >=256 us) |\n"
                    "|---|---|---|---|---|---|---|---|\n")
            for name, st in c["all_scenarios"].items():
                if not st: continue
                f.write(f"| {name} | {st['n']} | {st['min_ns']} | {st['median_ns']} | {st['p99_ns']} | "
                        f"{st['p999_ns']} | {st['max_ns']} | {' '.join(map(str, st['histogram']))} |\n")
            f.write("\n| scenario | cartesian median [ns] | p99.9 | max | servo max | restarts | "
                    "wake-ups > 1 ms late |\n|---|---|---|---|---|---|---|\n")
            for s in c["scenarios"]:
                if s["not_started"]: continue
                ca, se = s["tasks"]["cartesian"] or {}, s["tasks"]["servo"] or {}
                f.write(f"| {s['scenario']} | {ca.get('median_ns')} | {ca.get('p999_ns')} | "
                        f"{ca.get('max_ns')} | {se.get('max_ns')} | {s['restarts']} | "
                        f"{s['late_wakeups']} |\n")
            f.write("\n")
        f.write("| task | budget [ns] | host max [ns] (worst condition) | max instr. CM7 | "
                "max instr. aarch64 | stack CM7 [B] |\n|---|---|---|---|---|---|\n")
        for t in tasks:
            f.write(f"| {t['task']} | {t['budget_ns']} | {t.get('host_max_ns')} | "
                    f"{t['max_instructions_cm7']} | {t.get('max_instructions_a64', 'n/a')} | "
                    f"{t['stack_bytes_task']} |\n")
    else:
        f.write("\nHost timing skipped (WCET_HOST=0).\n")
print(open(f"{out}/report.md").read())
sys.exit(0 if repeat and a64_repeat and rep["stack_check_ok"] else 1)
PY
