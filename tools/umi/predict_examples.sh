#!/usr/bin/env bash
# make predict: the Monte-Carlo prediction of each example sequence under its default
# uncertainty (tools/umi/examples/<seq>.uncertainty.toml; with <seq>.world.toml when there is
# one), on all cores, and a summary table. Usage: predict_examples.sh UMI SAMPLES OUTDIR.
# Campaign directories are OUTDIR/<seq>-<SAMPLES>: a second run with the same count reads
# them (resume); after a change to an example's files remove OUTDIR/<seq>-<SAMPLES> (gcmsc-umi
# refuses a directory of another campaign).
set -eu
umi=$1 n=$2 out=$3
ex=tools/umi/examples
mkdir -p "$out"
sum="$out/REPORT.md"
{
  echo "# Predicted success of the example sequences (make predict)"
  echo
  echo "$n samples each, campaign seed 1, CAN path, $(nproc) jobs; $(date -u +%F) on $(hostname)."
  echo "P = every step ended with an accepted result code; 95 % Wilson score interval."
  echo
  echo "| sequence | uncertainty | P | 95 % interval | failing | wall s |"
  echo "|---|---|---|---|---|---|"
} >"$sum"
for u in "$ex"/*.uncertainty.toml; do
  seq=${u%.uncertainty.toml}.toml
  name=$(basename "$seq" .toml)
  world=()
  [ -f "$ex/$name.world.toml" ] && world=(--world "$ex/$name.world.toml")
  start=$(date +%s)
  "$umi" simulate "$seq" "${world[@]}" --samples "$n" --uncertainty "$u" --out "$out/$name-$n"
  secs=$(( $(date +%s) - start ))
  python3 - "$out/$name-$n/report.json" "$name" "$(basename "$u")" "$secs" >>"$sum" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
print("| %s | %s | %.3f | [%.3f, %.3f] | %d of %d | %s |" % (sys.argv[2], sys.argv[3],
      r["p_success"], r["p_lower"], r["p_upper"], len(r["failures"]), r["done"], sys.argv[4]))
P
done
cat "$sum"
