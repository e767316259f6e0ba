#!/usr/bin/env bash
# gcmsc-kin ik: fk -> ik round trip, JSON shape, error exits (2 bad arguments, 1 IK failure).
# The binary is $GCMSC_BIN_DIR/gcmsc-kin (the Makefile's test target exports
# GCMSC_BIN_DIR=$(HOST)/bin; default build/host/bin). Prints "N passed, N failed".
set -u
bin=${GCMSC_BIN_DIR:-build/host/bin}/gcmsc-kin
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
if [ ! -x "$bin" ]; then
  echo "FAIL: $bin not found (set GCMSC_BIN_DIR)"
  echo "0 passed, 1 failed"
  exit 1
fi

# The 12 pose numbers (3x4 row-major) of gcmsc-kin fk's JSON.
pose_of() {
  "$bin" fk "$@" | tr -d '{}[]",:T' | awk '{ for (i = 1; i <= 12; ++i) printf "%s%s", $i, (i < 12 ? " " : "\n") }'
}

# run_ik EXPECTED_RC NAME ARGS...: checks the exit code, and on failure one non-empty stderr line.
# It counts only a failure: each case below counts one pass when all of its checks hold.
run_ik() {
  local want=$1 name=$2
  shift 2
  local out err rc
  out=$("$bin" ik "$@" 2>/tmp/kin_cli_err.$$)
  rc=$?
  err=$(cat /tmp/kin_cli_err.$$)
  rm -f /tmp/kin_cli_err.$$
  if [ "$rc" != "$want" ]; then
    bad "$name: exit $rc, want $want (stderr: $err)"
    return 1
  fi
  if [ "$want" != 0 ]; then
    if [ -n "$out" ] || [ -z "$err" ] || ! echo "$err" | head -1 | grep -q '^gcmsc-kin: '; then
      bad "$name: want an error on stderr and nothing on stdout; got stdout '$out' stderr '$err'"
      return 1
    fi
  fi
  LAST_OUT=$out
  LAST_ERR=$err
  return 0
}

# 1. Round trips: ik(fk(q)) with a seed near q returns q, its configuration, a tiny residual.
check_round_trip() {
  local q=("$@")
  local seed=() i
  for i in "${q[@]}"; do seed+=("$(awk -v x="$i" 'BEGIN { printf "%.17g", x + 0.01 }')"); done
  # shellcheck disable=SC2046
  if run_ik 0 "round trip ${q[*]}" --seed "${seed[@]}" -- $(pose_of "${q[@]}"); then
    # Exactly {"q": [6 numbers], "config": "<arm>-<elbow>-<wrist>", "residual": number}.
    local num='-?[0-9][0-9.eE+-]*'
    local shape="^\\{\"q\": \\[$num(, $num){5}\\], \"config\": \"(right|left)-(up|down)-(noflip|flip)\", \"residual\": $num\\}$"
    if ! echo "$LAST_OUT" | grep -Eq "$shape"; then
      bad "round trip ${q[*]}: JSON shape $LAST_OUT"
      return
    fi
    local got
    got=$(echo "$LAST_OUT" | sed -E 's/.*"q": \[([^]]*)\].*"residual": ([^}]*)\}/\1 \2/' | tr -d ',')
    if awk -v got="$got" -v want="${q[*]}" 'BEGIN {
          n = split(got, g, " "); split(want, w, " ");
          if (n != 7) exit 1;
          for (i = 1; i <= 6; ++i) { d = g[i] - w[i]; if (d < 0) d = -d; if (d > 1e-9) exit 1 }
          if (g[7] < 0 || g[7] > 1e-12) exit 1 }'; then ok; else bad "round trip ${q[*]}: got $LAST_OUT"; fi
  fi
}
check_round_trip 0.1 0.5 -0.5 0.2 0.4 0.3
check_round_trip 0 0.78539816339744828 -3.1415926535897931 0 0.78539816339744828 0
check_round_trip -1.2 2.0 -2.5 1.0 -0.7 4.0
check_round_trip 2.5 3.5 0.5 -1.5 1.2 -4.2

# Corke's qn is right-up-noflip.
# shellcheck disable=SC2046
if run_ik 0 "qn config" --seed 0 0.7 3.0 0 0.7 0 -- $(pose_of 0 0.78539816339744828 3.1415926535897931 0 0.78539816339744828 0); then
  if echo "$LAST_OUT" | grep -q '"config": "right-up-noflip"'; then ok; else bad "qn config: $LAST_OUT"; fi
fi
# A flipped-wrist, elbow-down seed selects that branch for the same pose.
# shellcheck disable=SC2046
if run_ik 0 "branch by seed" --seed 0 0 0 0 -0.5 0 -- $(pose_of 0.1 0.5 -0.5 -1.0 0.4 0.3); then
  if echo "$LAST_OUT" | grep -q '"config": "right-down-flip"'; then ok; else bad "branch by seed: $LAST_OUT"; fi
fi

# 2. IK failures: exit 1 with the cause named.
run_ik 1 "beyond reach" --seed 0 0 0 0 0.5 0 -- 1 0 0 2.0 0 1 0 0 0 0 1 0.3 &&
  { echo "$LAST_ERR" | grep -q "out of reach" && ok || bad "beyond reach message: $LAST_ERR"; }
run_ik 1 "inside d3 cylinder" --seed 0 0 0 0 0.5 0 -- 1 0 0 0.05 0 1 0 0 0 0 1 0.3 &&
  { echo "$LAST_ERR" | grep -q "cylinder" && ok || bad "cylinder message: $LAST_ERR"; }
# q1 = 170 deg (limit 160 deg): joint limit, naming q1.
# shellcheck disable=SC2046
run_ik 1 "joint limit" --seed 2.8 0.6 -0.4 0.2 0.5 0.3 -- $(pose_of 2.9670597283903604 0.6 -0.4 0.2 0.5 0.3) &&
  { echo "$LAST_ERR" | grep -q "joint limit.*q1" && ok || bad "joint limit message: $LAST_ERR"; }

# 3. Bad arguments: exit 2.
P="1 0 0 0.5 0 1 0 0 0 0 1 0.3"
# shellcheck disable=SC2086
{
  run_ik 2 "no --seed" 0 0 0 0 0 0 -- $P && ok
  run_ik 2 "missing --" --seed 0 0 0 0 0 0 $P && ok
  run_ik 2 "5 seed angles" --seed 0 0 0 0 0 -- $P && ok
  run_ik 2 "7 seed angles" --seed 0 0 0 0 0 0 0 -- $P && ok
  run_ik 2 "11 pose numbers" --seed 0 0 0 0 0 0 -- 1 0 0 0.5 0 1 0 0 0 0 1 && ok
  run_ik 2 "13 pose numbers" --seed 0 0 0 0 0 0 -- $P 1 && ok
  run_ik 2 "non-number seed" --seed 0 0 x 0 0 0 -- $P && ok
  run_ik 2 "NaN seed" --seed 0 0 nan 0 0 0 -- $P && ok
  run_ik 2 "non-number pose" --seed 0 0 0 0 0 0 -- 1 0 0 0.5 0 1 0 0 0 0 1 0.3abc && ok
  run_ik 2 "NaN pose" --seed 0 0 0 0 0 0 -- 1 0 0 NaN 0 1 0 0 0 0 1 0.3 && ok
  run_ik 2 "inf pose" --seed 0 0 0 0 0 0 -- 1 0 0 0.5 0 1 0 inf 0 0 1 0.3 && ok
  run_ik 2 "non-orthonormal" --seed 0 0 0 0 0 0 -- 1.1 0 0 0.5 0 1 0 0 0 0 1 0.3 && ok
  run_ik 2 "nothing" && { echo "$LAST_ERR" | grep -q "expected --seed" && ok || bad "no-args message: $LAST_ERR"; }
}

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
