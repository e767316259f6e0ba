#!/usr/bin/env bash
# Deterministic budgets from the WCET harness (tools/wcet/wcet.sh): on the Cortex-M7 firmware and
# on aarch64 (qemu-aarch64 + the instruction-count plugin, every scenario) the counts repeat
# exactly and the worst 1 ms frame is at most 50,000 instructions; every task's worst-case stack
# (Cortex-M7) is at most 8 KiB; the stack analysis rejects a planted recursion and a planted
# unbounded (alloca) frame. Instructions, not cycles. The host timing part runs briefly (50
# frames per scenario, plain only) and only its report's shape is checked: timings are never
# asserted.
# Prints "N passed, N failed".
set -u
here=$(cd "$(dirname "$0")/../../.." && pwd)
B=${GCMSC_BUILD:-build}
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
if ! WCET_HOST_FRAMES=50 WCET_HOST_CONDITIONS=plain bash "$here/tools/wcet/wcet.sh" "$B" >"$B/wcet-test.log" 2>&1; then
  bad "wcet harness failed"; tail -30 "$B/wcet-test.log"
fi
rep=$B/wcet/report.json
if [ -f "$rep" ]; then
  python3 - "$rep" <<'PY' && ok "budgets hold" || bad "budgets"
import json, sys
r = json.load(open(sys.argv[1]))
errs = []
if not r["counts_repeat_exactly"]: errs.append("instruction counts differ between runs")
if not r["worst_frame_instructions_cm7"] <= 50000:
    errs.append(f"worst frame {r['worst_frame_instructions_cm7']} > 50000 instructions")
if r["worst_frame_instructions_cm7"] <= 0: errs.append("worst frame not measured")
names = {t["task"] for t in r["tasks"]}
if not {"servo", "cartesian", "command", "telemetry", "housekeeping"} <= names:
    errs.append(f"tasks missing: {names}")
A = r["aarch64"]
if not A["counts_repeat_exactly"]: errs.append("aarch64 instruction counts differ between runs")
if not A["worst_frame_instructions"] or A["worst_frame_instructions"] > 50000:
    errs.append(f"aarch64 worst frame {A['worst_frame_instructions']} > 50000 instructions (or none)")
if len(A["scenarios"]) < 3 + 16: errs.append(f"aarch64: only {len(A['scenarios'])} scenarios")
measured = [sc for sc in A["scenarios"] if not sc["not_started"]]
if len(measured) < 3 + 16:  # every paper task starts from its scene's posture
    errs.append(f"aarch64: only {len(measured)} scenarios measured")
for sc in measured:
    if not sc["frame"] or sc["frame"]["n"] != 200: errs.append(f"aarch64 {sc['scenario']}: frames not counted")
    if sc["start_failures"]: errs.append(f"aarch64 {sc['scenario']}: primitive failed to restart")
for must in ("worst_path", "worst_path_singular", "card_move"):
    if must not in [sc["scenario"] for sc in measured]: errs.append(f"aarch64: {must} not measured")
h = r["host_timing"]
if not h or [c["condition"] for c in h["conditions"]] != ["plain"]:
    errs.append("host timing missing")
else:
    for c in h["conditions"]:
        if len(c["scenarios"]) < 17: errs.append("host timing: scenarios missing")
        if sum(1 for x in c["scenarios"] if not x["not_started"]) < 17: errs.append("host timing: a scenario not measured")
        for name, st in c["all_scenarios"].items():
            if not st or st["n"] <= 0 or sum(st["histogram"]) != st["n"] or not (
                    st["min_ns"] <= st["median_ns"] <= st["p99_ns"] <= st["p999_ns"] <= st["max_ns"]):
                errs.append(f"host timing {name}: malformed {st}")
for t in r["tasks"]:
    if t["stack_bytes_task"] is None or t["stack_bytes_task"] > 8192:
        errs.append(f"task {t['task']} stack {t['stack_bytes_task']} > 8192")
    if t["deadline_misses"]: errs.append(f"task {t['task']} missed deadlines")
print(f"worst frame {r['worst_frame_instructions_cm7']} instructions (CM7), "
      f"{A['worst_frame_instructions']} (aarch64); stacks " +
      ", ".join(f"{t['task']} {t['stack_bytes_task']} B" for t in r["tasks"]))
for e in errs: print("  " + e)
sys.exit(1 if errs else 0)
PY
else
  bad "no $rep"
fi
# Planted violations: recursion and a variable-size frame must fail the stack check.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/r.c" <<'C'
int fact(int n) { return n <= 1 ? 1 : n * fact(n - 1); }
int dyn(int n) { volatile char buf[n]; buf[0] = 1; return buf[0]; }
void Reset_Handler(void) { volatile int x = fact(5) + dyn(7); (void)x; for (;;) {} }
C
arm-none-eabi-gcc -mcpu=cortex-m7 -mthumb -O0 -fstack-usage -nostdlib -c "$tmp/r.c" -o "$tmp/r.o" \
  && arm-none-eabi-gcc -mcpu=cortex-m7 -mthumb -nostdlib -Wl,-e,Reset_Handler -o "$tmp/r.elf" "$tmp/r.o" \
  || bad "planted program did not build"
for root in fact dyn; do
  out=$(cd "$tmp" && python3 "$here/tools/wcet/stack.py" arm-none-eabi-objdump r.elf . "^$root\$" 2>&1); rc=$?
  want=recursion; [ $root = dyn ] && want=unbounded_frames
  if [ "$rc" = 1 ] && grep -q "\"$want\"" <<<"$out" && { [ $root = fact ] || grep -A1 '"unbounded_frames"' <<<"$out" | grep -q dyn; }; then
    ok "stack check rejects planted $want ($root)"
  else
    bad "stack check accepted planted $root (rc=$rc)"; echo "$out" | head -20
  fi
done
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
