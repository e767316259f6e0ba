#!/usr/bin/env bash
# hostsim_cost.py (make bench-hostsim's parser) on a small callgrind.out with a known call graph:
# mj_step's inclusive cost, the rest, and the parts (the plant besides mj_step, setup less what
# the other parts count inside it). Runs in well under a second.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/callgrind.out" <<'CG'
# callgrind format
version: 1
positions: line
events: Ir
summary: 910

ob=(1) gcmsc-sim
fl=(1) main.cpp
fn=(1) main
3 10
cfn=(2) gcmsc::sim::SimRunner::Impl::setup()
calls=1 0
3 100
cfn=(3) gcmsc::sim::ArmPlant::tick(Eigen::Matrix<double, 6, 1, 0, 6, 1> const&)
calls=5 0
+1 600
cfn=(4) gcmsc::sim::(anonymous namespace)::CanArmIo::sense(Eigen::Matrix<double, 6, 1, 0, 6, 1> const&, gcmsc::sim::Sample&)
calls=5 0
* 200

fn=(2)
0 40
cfn=(3)
calls=1 0
0 60

fn=(3)
0 60
cob=(2) libmujoco.so
cfn=(5) mj_step
calls=6 0
0 600

ob=(2)
fn=(5)
0 600

ob=(1)
fn=(4)
0 150
-2 50
CG
python3 "$here/hostsim_cost.py" "$tmp/callgrind.out" --json >"$tmp/r.json"
python3 - "$tmp/r.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
p = r["parts"]
want = {"total": 910, "mj_step": 600, "rest": 310}
for k, v in want.items():
    assert r[k] == v, (k, r[k], v)
assert abs(r["ratio"] - 310 / 600) < 1e-12, r["ratio"]
assert p["can_rig"] == 200, p
assert p["plant"] == 60, p      # ArmPlant::tick (660 inclusive) - mj_step
assert p["setup"] == 40, p      # setup (100 inclusive) - its plant tick (60)
assert p["other"] == 10, p      # main's own
assert p["primitive"] == p["servo"] == p["logging"] == p["executive"] == 0, p
PY
# The report to a file first: grep -q closing a pipe early would break the writer's pipe.
python3 "$here/hostsim_cost.py" "$tmp/callgrind.out" --label demo >"$tmp/report.txt"
grep -q "rest/mj_step 51.7 %" "$tmp/report.txt"
echo "hostsim_cost_test: ok"
