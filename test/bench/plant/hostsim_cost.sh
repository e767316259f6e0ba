#!/usr/bin/env bash
# host_sim's own cost against the plant's, in instructions (make bench-hostsim): runs gcmsc-sim
# on a task under valgrind --tool=callgrind on the CAN path and on the direct path (--direct),
# and prints per path the run's instructions, mj_step's inclusive instructions, the rest of the
# stack (total - mj_step), its ratio to mj_step against the goal (CAN 25 %, direct 10 %) and the
# rest by part (hostsim_cost.py). Deterministic counts, no wall-clock figure.
#   hostsim_cost.sh GCMSC_SIM OUT_DIR [TASK.toml]   (default tasks/paper/door_open_auto.toml)
# Writes OUT_DIR/{can,direct}/ (the run's log.csv and result.json), OUT_DIR/callgrind.{can,direct}
# and OUT_DIR/report.txt. Exit 2 on a failed run, else 0 (met or not, the report says).
# About a minute a path on the development VM.
set -euo pipefail
if [ $# -lt 2 ] || [ "${1:-}" = --help ]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  [ "${1:-}" = --help ] && exit 0 || exit 2
fi
sim=$1
out=$2
task=${3:-tasks/paper/door_open_auto.toml}
here=$(cd "$(dirname "$0")" && pwd)
command -v valgrind >/dev/null || { echo "hostsim_cost: valgrind not installed (make deps)" >&2; exit 2; }
mkdir -p "$out"
: >"$out/report.txt"
for path in can direct; do
  flag=""
  goal=25
  [ "$path" = direct ] && flag=--direct && goal=10
  rm -rf "${out:?}/$path"
  if ! valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.$path" \
    "$sim" "$task" $flag --out "$out/$path" >"$out/valgrind.$path.log" 2>&1; then
    tail -20 "$out/valgrind.$path.log" >&2
    echo "hostsim_cost: gcmsc-sim failed on the $path path" >&2
    exit 2
  fi
  python3 "$here/hostsim_cost.py" "$out/callgrind.$path" --label "$(basename "$task" .toml) $path" \
    | tee -a "$out/report.txt"
  ratio=$(python3 "$here/hostsim_cost.py" "$out/callgrind.$path" --json |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["ratio"])')
  if python3 -c "import sys; sys.exit(0 if $ratio <= $goal / 100 else 1)"; then
    echo "  goal <= $goal % of mj_step: met" | tee -a "$out/report.txt"
  else
    echo "  goal <= $goal % of mj_step: NOT met" | tee -a "$out/report.txt"
    :
  fi
done
exit 0
