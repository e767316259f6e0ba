#!/usr/bin/env bash
# gcmsc-umi's Monte-Carlo prediction over the link (tools/umi/README.md, the link class): bad
# [link.KEY] tables refused with file:line:column before anything runs; the door sequence over
# the paper's 8 s round trip (4 s each way, no loss) predicted to succeed in every sample, each
# step's result and duration those of the nominal prediction, the first step held still for the
# authority handshake and its start to cross the link, the queued second step started at once; a
# gripper step waits for the result before it and its order to cross the link; a link with loss
# and an outage of the signal: an outage longer than the remote's 20 s link timeout fails the
# sample with link_loss, named per sample in the report, a short one does not; the same seeds give
# the same sample files and report when samples are run again and a sample rerun alone gives its
# recorded log. Wall time: docs/testing.md.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
door=tools/umi/examples/door.toml

# 1. bad link tables: field-level errors, nothing run
bad_file() {  # NAME REGEX: $w/bad.toml is refused with exit 2, the error matching REGEX
  $umi simulate "$door" --samples 2 --uncertainty "$w/bad.toml" --out "$w/bad" >"$w/o" 2>"$w/e"
  local rc=$?
  check "bad link table: $1" "[ $rc = 2 ] && grep -qE '$2' '$w/e' && [ ! -e '$w/bad' ]"
}
printf '[link.delay]\ndist = "uniform"\nmin = 1.0\nmax = 2.0\n' >"$w/bad.toml"
bad_file "an unknown key (the known ones listed)" \
  "bad.toml:1:1: link.delay: unknown .known: delay_s, dup, jitter_s, loss, outage_length_s, outage_start_s, reorder, reorder_hold_s."
printf '[link.delay_s]\ndist = "uniform"\nmin = 3.9\nmax = 4.1\n[link.loss]\ndist = "uniform"\nmin = 0.5\nmax = 1.5\n' >"$w/bad.toml"
bad_file "a loss probability above 1 (beside a good key)" \
  "bad.toml:5:1: link.loss: draws from 0.5 to 1.5; must stay within 0 .. 1$"
printf '[link.delay_s]\ndist = "normal"\nmean = 4.0\nstd = 1.0\n' >"$w/bad.toml"
bad_file "a delay whose normal reaches below 0 s" \
  "bad.toml:1:1: link.delay_s: draws from -2 to 10 s; must stay within 0 .. 60 s .a normal.s 6 std: use truncated_normal."
printf '[link.outage_start_s]\ndist = "uniform"\nmin = 1.0\nmax = 2.0\n' >"$w/bad.toml"
bad_file "an outage start without its length" \
  "bad.toml:1:1: link.outage_start_s: needs .link.outage_length_s."
printf '[link.jitter_s]\ndist = "uniform"\nmin = 0.5\nmax = 0.2\n' >"$w/bad.toml"
bad_file "max below min" "bad.toml:4:7: link.jitter_s: max must be above min"

# 2. a benign link: the paper's round trip, no loss
cat >"$w/benign.toml" <<'T'
[uncertainty]
name = "ground link"
[link.delay_s]                  # one way: the paper's 8 s round trip
dist = "uniform"
min = 3.95
max = 4.05
T
$umi simulate "$door" --out "$w/nominal" --no-plot >"$w/nominal.txt" 2>&1
$umi simulate "$door" --samples 2 --uncertainty "$w/benign.toml" --seed 5 --jobs 2 \
  --out "$w/b" --no-plot >"$w/b.txt" 2>&1; rc=$?
cat "$w/b.txt" | grep -v samples/s
python3 - "$w/b" "$w/nominal.txt" >"$w/py" 2>&1 <<'P'
import glob, json, re, sys, tomllib
d, nominal = sys.argv[1], open(sys.argv[2]).read()
nom = {m[0]: (m[1], float(m[2])) for m in
       re.findall(r"^predict \d+ (\w+): (\w+) after ([0-9.]+) s", nominal, re.M)}
r = json.load(open(d + "/report.json"))
assert r["done"] == 2 and r["successes"] == 2 and r["p_success"] == 1.0, r
s = [tomllib.load(open(f, "rb")) for f in sorted(glob.glob(d + "/samples/*.toml"))]
for x in s:
    delay = x["values"][0]
    assert 3.95 <= delay <= 4.05, x
    for st in x["step"]:
        assert st["ran"] and st["accepted"] and st["result"] == nom[st["label"]][0], (x, nom)
        assert abs(st["time_s"] - nom[st["label"]][1]) < 0.011, (x, nom)
    w1, w2 = x["step"][0]["wait_s"], x["step"][1]["wait_s"]
    # authority (request up, grant down) and the start up: at least three crossings, at most five
    # (the session's epoch handshake first)
    assert 3 * delay <= w1 <= 5 * delay + 0.1, (w1, delay)
    assert w2 < 0.05, w2  # queued behind the opening while it ran: started at once
    log = open(d + "/samples/%06d.log" % x["k"]).read()
    assert log.index("tx queue #3 close") < log.index("result #2 open"), "close not queued early"
assert r["steps"][0]["wait_s"]["min"] >= 3 * 3.95, r["steps"][0]
print("benign: 2 of 2; waits", [round(x["step"][0]["wait_s"], 3) for x in s], "s")
P
prc=$?; cat "$w/py"
check "8 s round trip, no loss: P = 1, each step as nominal, step 1 held 3..5 one-way delays, step 2 at once" \
  "[ $rc = 0 ] && [ $prc = 0 ]"

# 2b. a gripper step waits for the result before it and its order to cross the link
printf '[link.delay_s]\ndist = "uniform"\nmin = 1.9\nmax = 2.1\n' >"$w/grip_link.toml"
grip=$(dirname "$0")/fixtures/grip.toml   # grasp (close, 20 N), release (open)
$umi simulate "$grip" --scene tasks/paper/compliant_grasp.toml --samples 1 \
  --uncertainty "$w/grip_link.toml" --out "$w/g" --no-plot >/dev/null 2>&1; rc=$?
python3 - "$w/g/samples/000000.toml" >"$w/py" 2>&1 <<'P'
import sys, tomllib
x = tomllib.load(open(sys.argv[1], "rb"))
delay, (g, r) = x["values"][0], x["step"]
assert x["success"] and g["result"] == "closed_on_object" and r["result"] == "reached_width", x
assert 2 * delay <= r["wait_s"] <= 2 * delay + 0.1, (r["wait_s"], delay)  # result down, order up
print("release held %.3f s after the grasp (delay %.3f s)" % (r["wait_s"], delay))
P
prc=$?; cat "$w/py"
check "a gripper step starts two one-way delays after the step before it ended" "[ $rc = 0 ] && [ $prc = 0 ]"

# 3. a lossy link with an outage of the signal during the opening: the door opened, closed and
# opened again (its comment), so that the remote's link timeout (20 s) falls while a step runs
door3=$(dirname "$0")/fixtures/door3.toml   # the door opened, closed and opened again
cat >"$w/lossy.toml" <<'T'
[link.delay_s]
dist = "uniform"
min = 0.4
max = 0.6
[link.loss]
dist = "uniform"
min = 0.0
max = 0.1
[link.outage_start_s]           # station time; the opening runs from about 2.5 s to 15 s
dist = "uniform"
min = 6.0
max = 8.0
[link.outage_length_s]
dist = "uniform"
min = 5.0
max = 40.0
T
$umi simulate "$door3" --samples 3 --uncertainty "$w/lossy.toml" --seed 2 --jobs 2 \
  --out "$w/l" >"$w/l.txt" 2>&1; rc=$?
cat "$w/l.txt" | grep -v samples/s
python3 - "$w/l" >"$w/py" 2>&1 <<'P'
import glob, json, sys, tomllib
d = sys.argv[1]
r = json.load(open(d + "/report.json"))
v = r["variables"]
L = v.index("link.outage_length_s")
s = [tomllib.load(open(f, "rb")) for f in sorted(glob.glob(d + "/samples/*.toml"))]
fails = {f["sample"]: f["cause"] for f in r["failures"]}
long = short = 0
for x in s:
    n = x["values"][L]
    if n > 22.0:  # longer than the remote's link timeout: the step running then ends link_loss
        long += 1
        assert not x["success"] and x["cause"].endswith(": link_loss"), x
        assert fails[x["k"]] == x["cause"], (fails, x)
        log = open(d + "/samples/%06d.log" % x["k"]).read()
        assert "link lost:" in log and "link_loss after" in log, "sample %d's log" % x["k"]
    elif n < 18.0:  # shorter: retransmissions carry the session over it
        short += 1
        assert x["success"], x
assert long and short, ("want both outcomes in 3 samples (seed 2)", long, short)
assert "wait_s" in r["steps"][0] and "rho_wait" in r["sensitivity"][0]["steps"][0], r["steps"][0]
print("lossy: %d long outages (link_loss), %d short (success)" % (long, short))
P
prc=$?; cat "$w/py"
check "an outage longer than the link timeout fails with link_loss (named per sample), a short one does not" \
  "[ $rc = 0 ] && [ $prc = 0 ]"
check "report.md lists a failing sample with its seed and link_loss" \
  "grep -qE '^- sample [0-9]+ \\(seed [0-9a-f]{16}\\): step [23] (close|reopen): link_loss' '$w/l/report.md'"

# 4. the same seeds, the same outcome: a sample's files removed and run again by one job give
# the same files, and the same report; a sample rerun alone prints its recorded log
cp -r "$w/l/samples" "$w/samples1"
cp "$w/l/report.json" "$w/report1.json"
rm "$w/l/samples/000001."*
$umi simulate "$door3" --samples 3 --uncertainty "$w/lossy.toml" --seed 2 --jobs 1 \
  --out "$w/l" --no-plot >/dev/null 2>"$w/l2.err"
check "the same seeds run again: the same sample files and logs" \
  "grep -q '2 of samples 0..2 already done' '$w/l2.err' && diff -r '$w/samples1' '$w/l/samples' >/dev/null"
check "the same seeds run again: the same report" "cmp '$w/report1.json' '$w/l/report.json'"
k=$(python3 -c "import json; print(json.load(open('$w/l/report.json'))['failures'][0]['sample'])")
$umi simulate "$door3" --samples 3 --uncertainty "$w/lossy.toml" --seed 2 --out "$w/l" \
  --sample "$k" >"$w/one.txt" 2>&1
check "--sample K reruns sample K: its recorded log line for line, its predict.csv" \
  "diff <(grep -E '^(predict|\\[)' '$w/one.txt' | grep -v 'predict: \\(per-cycle\\|plot\\)') '$w/l/samples/00000$k.log' && [ -s '$w/l/sample-$k/predict.csv' ]"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
