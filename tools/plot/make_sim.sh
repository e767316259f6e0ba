#!/usr/bin/env bash
# make_sim.sh GCMSC_SIM OUT_DIR TASK_DIR...
# `make sim`: runs every task file of each TASK_DIR through gcmsc-sim (10 ms Cartesian period, as
# the paper), renders the paper's figures with gnuplot, the video of each run from its logged
# states (gcmsc-render, after the run) and writes OUT_DIR/REPORT.md and OUT_DIR/index.html. A task
# with the virtual force field on (`field = true` in [fusion]) is also run with it off (the
# monitor kept), into OUT_DIR/<task>/nofield, and its figure shows both runs. The tasks run in
# parallel, one job per core (SIM_JOBS, default nproc); a line per task as it ends, and the total
# wall time. SIM_VIDEO=0 skips the videos; SIM_FPS sets their frame rate (default 25).
set -uo pipefail
sim=$1 out=$2
shift 2
render=$(dirname "$sim")/gcmsc-render
jobs=${SIM_JOBS:-$(nproc)}
video=${SIM_VIDEO:-1}
fps=${SIM_FPS:-25}
t0=$EPOCHREALTIME
# Seconds since a $EPOCHREALTIME stamp.
since() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }
tasks="$*"
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
# task -> "figure layout" list and the paper's value (Sec. VIII).
declare -A FIGS PAPER
FIGS[compliant_grasp]="-:xyz -:fz";      PAPER[compliant_grasp]="force control levels the gripper on the lug and moves the arm as the fingers close; -10 N along Z"
FIGS[compliant_ungrasp]="-:xyz";          PAPER[compliant_ungrasp]="gripper opens; force control nulls the contact forces, springs keep it from drifting"
FIGS[oru_removal]="2:fz";                 PAPER[oru_removal]="stops on posThreshold 160 mm; force-driven speed capped at 30 mm/s, force stays below 15 N"
FIGS[oru_insertion]="3:fz";               PAPER[oru_insertion]="ends on endTime; -15 N setpoint"
FIGS[card_slide]="6:fz";                  PAPER[card_slide]="slides to the backplane at -15 N"
FIGS[card_seat]="7:fz";                   PAPER[card_seat]="seats at -60 N"
FIGS[card_unseat]="8:fz";                 PAPER[card_unseat]="+60 N breaks it free; speed then capped at 2.5 mm/s"
FIGS[door_open_auto]="11:rot 12:xyz";     PAPER[door_open_auto]="door opened 30 deg; stops on endAngErr 0.1 deg"
FIGS[door_open_auto_nosprings]="13:rot";  PAPER[door_open_auto_nosprings]="max 21.6 deg, sags after the nominal segment, stops on endTime"
FIGS[door_close]="14:rot 15:xyz";         PAPER[door_close]="closes the 30 deg; stops on endTransVel/endAngVel"
FIGS[door_open_teleop]="-:rot";           PAPER[door_open_teleop]="door follows the grip's 1-DOF rotation"
FIGS[card_insertion]="-:fz";              PAPER[card_insertion]="operator partially inserts the card (camera mode); zero-setpoint force control nulls the contact forces"
FIGS[bolt_seating]="-:fz";                PAPER[bolt_seating]="operator puts the socket on the bolt (camera mode) while force control complies"
FIGS[bolt_unscrew]="-:tz";                PAPER[bolt_unscrew]="stops at 90 deg on orientThreshold"
FIGS[bolt_screw]="-:tz";                  PAPER[bolt_screw]="90 deg on orientThreshold, or on time"
FIGS[dome_cleaning]="-:env -:xyz";        PAPER[dome_cleaning]="about 20 N normal force while the operator moves; pad turns to the normal"
FIGS[card_teleop_field]="-:field -:fz";   PAPER[card_teleop_field]="not a Sec. VIII task: Sec. I's virtual force field keeps the teleoperated gripper off the card chassis"
# One task: its runs, video, figures; report_row.md and summary.tsv in its directory.
task_job() {
  f=$1
  name=$(basename "$f" .toml)
  dir=$out/$name
  mkdir -p "$dir"
  t1=$EPOCHREALTIME
  "$sim" "$f" --out "$dir" --states --states-fps "$fps" >"$dir/stdout.json" 2>"$dir/stderr.txt"
  rc=$?
  vnote=""
  rm -f "$dir/video.mp4"
  if [ "$video" = 1 ] && [ -s "$dir/states.csv" ]; then
    "$render" "$dir" --out "$dir/video.mp4" >"$dir/render.txt" 2>&1 || vnote=" (no video: $(tail -1 "$dir/render.txt"))"
  fi
  field_note=""
  if grep -qx 'field = true' "$f"; then
    mkdir -p "$dir/nofield"
    sed 's/^field = true$/field = false/' "$f" >"$dir/nofield/$name.toml"
    "$sim" "$dir/nofield/$name.toml" --out "$dir/nofield" >"$dir/nofield/stdout.json" 2>&1
    nf=$(grep -m1 '"result"' "$dir/nofield/result.json" 2>/dev/null | sed -E 's/.*: "([^"]*)".*/\1/')
    nfmin=$(grep -m1 '"obstacle_min_mm"' "$dir/nofield/result.json" 2>/dev/null | sed -E 's/.*: ([^,]*),?/\1/')
    field_note=", field off: $nf at $nfmin mm"
  fi
  js=$dir/result.json; [ -s "$js" ] || js=$dir/stdout.json
  get() { grep -m1 "\"$1\"" "$js" 2>/dev/null | sed -E 's/.*: "?([^",]*)"?,?/\1/'; }
  result=$(get result); [ -n "$result" ] || result="not run (rc=$rc: $(tail -1 "$dir/stderr.txt"))"
  key="t_end $(get t_end_s) s, env $(get env_start) -> $(get env_final) (min $(get env_min), max $(get env_max)) $(get env_unit), max force vel $(get max_force_vel_mm_s) mm/s, max abs Fz $(get max_abs_force_z_n) N, final Fz $(get final_force_z_n) N"
  [ -n "$(get obstacle_min_mm)" ] && key="$key, nearest obstacle $(get obstacle_min_mm) mm (field on)$field_note"
  [ "$(get started)" = "true" ] || key="$(get error)"
  figs="" figlist=""
  for spec in ${FIGS[$name]:-"-:fz"}; do
    num=${spec%%:*} layout=${spec##*:}
    png=$out/fig_${name}_${layout}.png
    [ "$num" != "-" ] && png=$out/fig${num}_${name}.png
    if [ -s "$dir/log.csv" ] && [ "$(wc -l <"$dir/log.csv")" -gt 2 ]; then
      label="$name"; [ "$num" != "-" ] && label="Fig. $num: $name"
      FIELD_SAFETY_MM=$(sed -nE 's/^safetyDistance = ([0-9.]+).*/\1/p' "$f") \
        bash "$here/plot_task.sh" "$layout" "$dir" "$png" "$label (sim, $result)" \
        && figs="$figs [$(basename "$png")]($(basename "$png"))" && figlist="$figlist $(basename "$png")"
    fi
  done
  printf '| %s | %s | %s | %s | %s |\n' "$name" "$result" "$key" "${PAPER[$name]:-}" "${figs:-none}" >"$dir/report_row.md"
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$result" "$key" "${PAPER[$name]:-}" "$figlist" >"$dir/summary.tsv"
  printf 'make sim: %-28s %-22s %5.1f s%s\n' "$name" "$result" "$(since "$t1")" "$vnote"
}
export -f task_job since
export sim render out video fps t0 here tasks
export FIGS_DECL="$(declare -p FIGS PAPER)"
files=$(for d in "$@"; do ls "$d"/*.toml; done)
n=$(echo "$files" | wc -w)
echo "make sim: $n tasks on $jobs parallel jobs"
echo "$files" | xargs -P "$jobs" -I{} bash -c 'eval "$FIGS_DECL"; task_job "$1"' _ {}
report=$out/REPORT.md
{
  echo "# make sim: the paper's Sec. VIII tasks in simulation"
  echo
  echo "Generated by \`make sim\` ($(date -u +%Y-%m-%dT%H:%MZ)): every task file of \`$tasks\` run by"
  echo "\`gcmsc-sim\` at the paper's 10 ms Cartesian period (1 ms servo and plant), MuJoCo PUMA 560"
  echo "plant. \`env\` is the environment's own coordinate (door angle deg, travel mm, bolt angle deg)."
  echo "The same with the videos: [index.html](index.html)."
  echo
  echo "| task | result | key figure | paper | figure file |"
  echo "|---|---|---|---|---|"
  for f in $files; do cat "$out/$(basename "$f" .toml)/report_row.md"; done
  echo
  echo "Runs: \`$out/<task>/log.csv\`, \`result.json\`, \`video.mp4\`. Environments not modelled yet report"
  echo "\`env_unavailable\` (see host_sim/envs/README.md for what exists)."
} >"$report"
python3 "$here/index_html.py" "$out" $(for f in $files; do basename "$f" .toml; done)
echo "make sim: report $report, page $out/index.html"
printf 'make sim: total wall time %.0f s (%d tasks, %d jobs)\n' "$(since "$t0")" "$n" "$jobs"
