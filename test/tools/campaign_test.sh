#!/usr/bin/env bash
# gcmsc-soak and gcmsc-faults in brief (the long runs are make soak and make faults): a two-round
# soak of two tasks passes every check and a zero tolerance is caught; a 20-seed campaign that
# holds seed 236 (a hand-controller EMCY on the autonomous card_slide, which must carry on) and
# four of the uplink classes (a link dropout, a link lost for good, a station restart, a card
# restart during the station's sequence) passes with its table; reruns are reproducible; bad
# options are refused. The binaries are in
# $GCMSC_BIN_DIR (default build/host/bin). Prints "N passed, N failed".
set -u
bin=${GCMSC_BIN_DIR:-build/host/bin}
soak=$bin/gcmsc-soak
faults=$bin/gcmsc-faults
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() {
  if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi
}
for b in "$soak" "$faults"; do
  [ -x "$b" ] || { echo "missing $b"; echo "0 passed, 1 failed"; exit 1; }
done

check "soak --help" '"$soak" --help | grep -q -- "--rss-slack-kb"'
check "soak bad option exits 2" '"$soak" --cycles x >/dev/null 2>&1; [ $? = 2 ]'
two=(--task tasks/paper/card_seat.toml --task tasks/paper/compliant_grasp.toml)
"$soak" --cycles 1 "${two[@]}" --out "$tmp/soak" >"$tmp/soak.txt"
rc=$?
check "short soak passes" '[ $rc = 0 ] && grep -q "2 tasks, 2 rounds, 4 runs.*: 0 failed" "$tmp/soak.txt"'
check "short soak wrote its files" '[ -s "$tmp/soak/card_seat/log.csv" ] && [ -s "$tmp/soak/summary.txt" ]'
"$soak" --cycles 1 "${two[@]}" --env-tol 0 --out "$tmp/soak0" >"$tmp/soak0.txt"
rc=$?
check "zero tolerance: the noise of round 1 is caught" \
  '[ $rc = 1 ] && grep -q "FAIL round 1 .*env_final" "$tmp/soak0.txt"'

check "faults --help" '"$faults" --help | grep -q -- "--plan"'
check "faults bad option exits 2" '"$faults" --runs 0 >/dev/null 2>&1; [ $? = 2 ]'
"$faults" --plan --seed 225 --runs 20 >"$tmp/plan1.txt"
"$faults" --plan --seed 225 --runs 20 >"$tmp/plan2.txt"
check "draws reproducible from the seed" 'cmp -s "$tmp/plan1.txt" "$tmp/plan2.txt" && [ $(wc -l <"$tmp/plan1.txt") = 20 ]'
check "seed 236 draws a hand-controller EMCY on card_slide" \
  'grep -qP "^236\tsensor_emcy\thand controller\tcard_slide\t" "$tmp/plan1.txt"'
for k in link_dropout link_loss_permanent station_restart card_restart_sequence; do
  check "the window draws $k" 'grep -qP "^\d+\t$k\t" "$tmp/plan1.txt"'
done
"$faults" --seed 225 --runs 20 --jobs 2 --out "$tmp/faults" >"$tmp/faults.txt"
rc=$?
check "20-run campaign passes" '[ $rc = 0 ] && grep -q "faults: 20 runs (seeds 225..244), 0 failed" "$tmp/faults.txt"'
check "seed 236 carried on" 'grep -qP "^236\t.*\t1\tcarried on" "$tmp/faults/runs.tsv"'
check "the station restart stopped with link_loss in 1 cycle" \
  'grep -qP "^231\tstation_restart\t.*\tlink_loss\tlink_loss\tstop_requested\t1\t1\t1\t" "$tmp/faults/runs.tsv"'
check "summary table has every class" '[ $(grep -c "^| [a-z_]* | " "$tmp/faults/summary.md") = 23 ]'
"$faults" --seed 231 --runs 2 --jobs 1 --out "$tmp/rerun" >/dev/null
check "a rerun of two seeds gives their lines again" \
  'diff <(grep -P "^23[12]\t" "$tmp/faults/runs.tsv") <(grep -P "^23[12]\t" "$tmp/rerun/runs.tsv")'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
