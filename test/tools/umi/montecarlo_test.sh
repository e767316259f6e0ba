#!/usr/bin/env bash
# gcmsc-umi's Monte-Carlo prediction (tools/umi/README.md, "Monte-Carlo prediction"): bad
# uncertainty files refused with file:line:column before anything runs; a small campaign of a
# short ORU pull whose connector's holding friction is uncertain (its report, the Wilson interval
# recomputed here, the failing samples, the sensitivity's sign, the PNGs); a sample rerun alone
# gives its recorded result; an interrupted campaign resumes without rerunning what it has and
# reports the same; --jobs does not change the report; a directory of another campaign is
# refused; send --require-success refuses a sequence that fails in most samples and sends one
# that succeeds to gcmsc-sim --remote on loopback. Wall time: docs/testing.md.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
rpid=""
cleanup() { [ -n "$rpid" ] && kill "$rpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT

pull=$(dirname "$0")/fixtures/pull.toml   # a short ORU pull (its comment)
# The pull breaks the pin free only if its 15 N setpoint beats the holding friction.
cat >"$w/sticky.toml" <<'T'
[uncertainty]
name = "sticky connector"
[scene.oru_hold_friction_n]
dist = "uniform"
min = 12.0
max = 22.0
[scene.oru_slide_friction_n]
dist = "truncated_normal"
mean = 3.0
std = 0.5
min = 2.0
max = 4.0
T
cat >"$w/smooth.toml" <<'T'
[scene.oru_hold_friction_n]
dist = "uniform"
min = 6.0
max = 12.0
T

# 1. bad files: field-level errors, nothing run
bad_file() {  # NAME REGEX: the file $w/bad.toml is refused with exit 2, the error matching REGEX
  $umi simulate "$pull" --samples 2 --uncertainty "$w/bad.toml" --out "$w/bad" >"$w/o" 2>"$w/e"
  local rc=$?
  check "bad uncertainty file: $1" "[ $rc = 2 ] && grep -qE '$2' '$w/e' && [ ! -e '$w/bad' ]"
}
printf '[scene.door_mass_kg]\ndist = "uniform"\nmin = 2.0\nmax = 4.0\n' >"$w/bad.toml"
bad_file "a key the scene does not have" "bad.toml:1:1: scene.door_mass_kg: not a key of the sequence.s scenes"
printf '[scene.oru_hold_friction_n]\ndist = "uniform"\nmin = 5.0\nmax = 50.0\n' >"$w/bad.toml"
bad_file "a range beyond the scene's" "bad.toml:1:1: scene.oru_hold_friction_n: a draw of 50.*must be within 0 .. 40 N"
printf '[scene.oru_hold_friction_n]\ndist = "normal"\nmean = 10.0\nstd = 3.0\n' >"$w/bad.toml"
bad_file "a normal that leaves the range" "use truncated_normal"
printf '[scene.oru_hold_friction_n]\ndist = "gamma"\nmin = 5.0\nmax = 6.0\n' >"$w/bad.toml"
bad_file "an unknown distribution" "bad.toml:2:8: scene.oru_hold_friction_n.dist: must be"
printf '[scene.oru_hold_friction_n]\ndist = "uniform"\nmin = 8.0\nmax = 6.0\n' >"$w/bad.toml"
bad_file "max below min" "bad.toml:4:7: scene.oru_hold_friction_n: max must be above min"
printf '[arm.payload_mass_kg]\ndist = "uniform"\nmin = 1.0\nmax = 8.0\n' >"$w/bad.toml"
bad_file "an arm payload beyond its range" "bad.toml:1:1: arm.payload_mass_kg: draws from 1 to 8 kg; must stay within 0 .. 5 kg"
printf '[arm.friction_scale]\ndist = "uniform"\nmin = -1.0\nmax = 2.0\n' >"$w/bad.toml"
bad_file "a negative joint friction factor" "bad.toml:1:1: arm.friction_scale: draws from -1 to 2; must stay within 0 .. 5"
printf '[arm.payload_com_mm]\ndist = "normal"\nmean = 0.0\nstd = 5.0\n' >"$w/bad.toml"
bad_file "a payload centre without its mass" "bad.toml:1:1: arm.payload_com_mm: needs .arm.payload_mass_kg."
printf '[arm.payload_kg]\ndist = "uniform"\nmin = 1.0\nmax = 2.0\n' >"$w/bad.toml"
bad_file "an unknown arm key" "arm.payload_kg: unknown .known: friction_scale, payload_com_mm, payload_mass_kg."
printf '[operator.time_scale]\ndist = "uniform"\nmin = 0.9\nmax = 1.1\n' >"$w/bad.toml"
bad_file "operator jitter without a scripted operator" "has no scripted operator"
printf '[sensor.force_scale]\ndist = "uniform"\nmin = 0.9\nmax = 1.1\nmean = 1\n' >"$w/bad.toml"
bad_file "a key the distribution does not take" "unknown key .mean."

# 2. a campaign
t0=$(date +%s.%N)
$umi simulate "$pull" --samples 6 --uncertainty "$w/sticky.toml" --seed 7 --jobs 2 \
  --out "$w/c" >"$w/c.txt" 2>"$w/c.err"; rc=$?
echo "campaign of 6 samples: $(echo "$(date +%s.%N) - $t0" | bc) s wall"
cat "$w/c.txt"
check "campaign runs (exit 0), a progress bar on stderr" "[ $rc = 0 ] && grep -q '6/6 samples' '$w/c.err'"
check "one sample file and log each" "[ \$(ls '$w/c/samples/'*.toml | wc -l) = 6 ] && [ \$(ls '$w/c/samples/'*.log | wc -l) = 6 ]"
check "report.md, report.json, a histogram and the sensitivity plot" \
  "[ -s '$w/c/report.md' ] && file '$w/c/hist_step1.png' | grep -q PNG && file '$w/c/sensitivity.png' | grep -q PNG"
python3 - "$w/c" >"$w/py" 2>&1 <<'P'
import json, math, sys, glob, tomllib
d = sys.argv[1]
r = json.load(open(d + "/report.json"))
s = [tomllib.load(open(f, "rb")) for f in sorted(glob.glob(d + "/samples/*.toml"))]
k = sum(x["success"] for x in s); n = len(s)
z = 1.959963984540054; p = k / n
c = (p + z * z / (2 * n)) / (1 + z * z / n); h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
assert r["done"] == n == 6 and r["successes"] == k and not r["partial"], r
assert abs(r["p_lower"] - max(0, c - h)) < 1e-9 and abs(r["p_upper"] - min(1, c + h)) < 1e-9, (r, c, h)
assert 0 < k < n, "the sticky connector must give both outcomes in 6 samples (seed 7)"
fails = {f["sample"] for f in r["failures"]}
assert fails == {x["k"] for x in s if not x["success"]}, fails
for x in s:  # success iff the holding friction is below the 15 N pull
    assert x["success"] == (x["values"][0] < 15.0), x
    assert x["success"] or x["step"][0]["result"] == "end_time", x
sens = {e["variable"]: e for e in r["sensitivity"]}
assert sens["scene.oru_hold_friction_n"]["rho_success"] < -0.5, sens
print("report ok: %d of %d, [%.3f, %.3f]" % (k, n, r["p_lower"], r["p_upper"]))
P
rc=$?; cat "$w/py"
check "report: counts, Wilson interval, failures, success iff hold < 15 N, rho < -0.5" "[ $rc = 0 ]"
check "report.md lists the failing samples with seeds and causes" \
  "grep -qE '^- sample [0-9]+ \\(seed [0-9a-f]{16}\\): step 1 pull: end_time' '$w/c/report.md'"

# 2b. the arm beyond its models: three to five times every joint's friction slows the pull, so
# every sample stops on its posThreshold with the ORU less far out than the nominal prediction
$umi simulate "$pull" --out "$w/nominal" >"$w/nominal.txt" 2>&1
printf '[arm.friction_scale]\ndist = "uniform"\nmin = 3.0\nmax = 5.0\n' >"$w/friction.toml"
$umi simulate "$pull" --samples 2 --uncertainty "$w/friction.toml" --seed 3 --jobs 2 \
  --out "$w/f" >"$w/f.txt" 2>&1
python3 - "$w/f" "$w/nominal.txt" >"$w/py" 2>&1 <<'P'
import glob, re, sys, tomllib
nominal = float(re.search(r"^predict 1 pull: pos_threshold .* env ([0-9.]+) mm",
                          open(sys.argv[2]).read(), re.M).group(1))
s = [tomllib.load(open(f, "rb")) for f in sorted(glob.glob(sys.argv[1] + "/samples/*.toml"))]
assert len(s) == 2, s
for x in s:
    assert len(x["values"]) == 6 and all(3.0 <= v <= 5.0 for v in x["values"]), x
    st = x["step"][0]
    assert st["result"] == "pos_threshold" and st["env"] < nominal - 0.2, (x, nominal)
print("nominal %.3f mm; friction x3..5: %s mm" % (nominal, [round(x["step"][0]["env"], 3) for x in s]))
P
rc=$?; cat "$w/py"
check "arm.friction_scale: six variables a sample, every sample's pull slower than nominal" \
  "[ $rc = 0 ] && grep -q 'arm.friction_scale.j6' '$w/f/report.json'"

# 3. one sample alone
k=$(python3 -c "import json; print(json.load(open('$w/c/report.json'))['failures'][0]['sample'])")
$umi simulate "$pull" --samples 6 --uncertainty "$w/sticky.toml" --seed 7 --out "$w/c" \
  --sample "$k" >"$w/one.txt" 2>&1
check "--sample K reruns sample K: its recorded result, its log and plot" \
  "grep -q 'predict 1 pull: end_time' '$w/one.txt' && diff <(grep '^predict 1' '$w/c/samples/00000$k.log') <(grep '^predict 1' '$w/one.txt') && file '$w/c/sample-$k/predict.png' | grep -q PNG"

# 4. resume: a lost sample is run again, the others are not
cp "$w/c/report.json" "$w/report1.json"
rm "$w/c/samples/000002.toml"
$umi simulate "$pull" --samples 6 --uncertainty "$w/sticky.toml" --seed 7 --out "$w/c" \
  --no-plot >"$w/c2.txt" 2>"$w/c2.err"
check "resume: 5 of 6 already done, only the missing one runs" "grep -q '5 of samples 0..5 already done' '$w/c2.err' && grep -q '1/1 samples' '$w/c2.err'"
check "resume: the same report" "cmp '$w/report1.json' '$w/c/report.json'"

# 5. one job gives the same report as two
$umi simulate "$pull" --samples 6 --uncertainty "$w/sticky.toml" --seed 7 --jobs 1 \
  --out "$w/c1" --no-plot >/dev/null 2>&1
check "--jobs 1 and --jobs 2: the same report (but for its directory)" \
  "diff <(sed 's|$w/c1|D|g' '$w/c1/report.json') <(sed 's|$w/c|D|g' '$w/report1.json')"

# 6. another campaign's directory
$umi simulate "$pull" --samples 6 --uncertainty "$w/sticky.toml" --seed 8 --out "$w/c" \
  >/dev/null 2>"$w/e"; rc=$?
check "a directory of another campaign (other seed) is refused" "[ $rc = 2 ] && grep -q 'holds another campaign' '$w/e'"

# 7. send --require-success
$umi keygen "$w/k" >/dev/null
$umi send "$pull" --remote 127.0.0.1:9 --key "$w/k" --require-success 0.8 --samples 6 \
  --uncertainty "$w/sticky.toml" --mc-seed 7 --mc-out "$w/c" --quiet >"$w/s1" 2>"$w/e"; rc=$?
cat "$w/e" | tail -2
check "send --require-success 0.8: refused, the lower bound said, nothing sent (exit 1)" \
  "[ $rc = 1 ] && grep -q 'REFUSED: the 95 % interval.s lower bound 0\\.[0-9]* .* is below 0.800; nothing sent' '$w/e' && ! grep -q '^tx\\|session' '$w/s1' && grep -q '6 of samples' '$w/e'"
port=$((23000 + $$ % 20000))
$sim tasks/paper/oru_removal.toml --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED >"$w/remote.log" 2>&1 &
rpid=$!
waitfor "$w/remote.log" listening
timeout 60 $umi send "$pull" --remote 127.0.0.1:$port --key "$w/k" --time-scale $SPEED \
  --require-success 0.5 --samples 6 --uncertainty "$w/smooth.toml" --mc-out "$w/ok" --quiet \
  >"$w/s2" 2>&1; rc=$?
kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
tail -3 "$w/s2"
check "send --require-success 0.5 with a smooth connector: 6 of 6, lower bound 0.610, sent and run" \
  "[ $rc = 0 ] && grep -q 'lower bound 0.610 (P = 1.000, 6 of 6 samples): sending' '$w/s2' && grep -q '1 primitives run, 1 results' '$w/remote.log'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
