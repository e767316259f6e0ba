#!/usr/bin/env bash
# Every #include runs one way (mk/check_includes.py, docs/architecture.md): the tree passes, and a
# copy of the tree with one planted wrong-way edge of each kind fails, naming that edge.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
out=$(python3 "$root/mk/check_includes.py" --root "$root" 2>&1); rc=$?
[ $rc = 0 ] && ok "tree: $(tail -1 <<<"$out")" || { bad "tree has wrong-way includes"; echo "$out"; }
# docs/architecture.md's picture of the edges (the block after "<!-- include-edges -->") is the
# code's: the same set of part -> part edges.
doc=$(awk '/<!-- include-edges -->/{m=1; next} m && /^```/{if (++f == 2) exit; next} m && f == 1' \
  "$root/docs/architecture.md" | sed -E 's/^ *//; s/ +[0-9]+ *$//; s/ +/ /g' | sort)
code=$(python3 "$root/mk/check_includes.py" --root "$root" --edges | sort)
if [ -n "$doc" ] && [ "$doc" = "$code" ]; then ok "docs/architecture.md shows the code's $(wc -l <<<"$code") edges"
else bad "docs/architecture.md's include edges differ from the code's"; diff <(echo "$doc") <(echo "$code"); fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
(cd "$root" && git ls-files | grep -E '^(core|drivers|executive|board|host_sim|tools)/' | cpio -pdm --quiet "$tmp")
plant() {  # name file line expected-pattern
  local name=$1 file=$2 line=$3 want=$4 before o r
  cp "$tmp/$file" "$tmp/$file.orig"
  printf '%s\n' "$line" | cat - "$tmp/$file.orig" >"$tmp/$file"
  o=$(python3 "$root/mk/check_includes.py" --root "$tmp" 2>&1); r=$?
  mv "$tmp/$file.orig" "$tmp/$file"
  if [ $r = 1 ] && grep -qE "$want" <<<"$o"; then ok "planted $name is caught"; else bad "planted $name: rc=$r"; echo "$o" | tail -3; fi
}
plant "core -> host_sim" core/gcmsc/gcmsc.cpp '#include "host_sim/sim/runner.hpp"' \
  '^core/gcmsc/gcmsc.cpp:1: core -> host_sim'
plant "drivers -> executive" drivers/devices/codec.cpp '#include "executive/executive.hpp"' \
  'drivers -> executive'
plant "board -> host_sim" board/linux/main.cpp '#include "host_sim/can/sim_bus.hpp"' \
  'board/linux -> host_sim'
plant "firmware -> card" board/firmware/systick.cpp '#include "board/linux/can_arm.hpp"' \
  'board/firmware -> board/linux'
plant "host_sim -> tools" host_sim/sim/runner.cpp '#include "tools/umi/sequence.hpp"' \
  'host_sim -> tools'
plant "product -> test" tools/kin/main.cpp '#include "test/core/uplink/test_support.hpp"' \
  'may not include test/'
plant "core -> OS header" core/arm/puma560.cpp '#include <unistd.h>' 'core includes <unistd.h>'
plant "MuJoCo outside the plant" host_sim/envs/door_env.cpp '#include <mujoco/mujoco.h>' \
  'includes <mujoco/mujoco.h>'
echo "$pass passed, $fail failed"
[ $fail = 0 ]
