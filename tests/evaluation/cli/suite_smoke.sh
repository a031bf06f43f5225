#!/usr/bin/env bash
# CTest's end-to-end run: `pgt suite` over every scenario at seeds 1-3, two runs at a time, with
# reports. Fails on an unexpected check failure (exit 1), a run that could not finish (exit 2), or
# a missing output; expected failures (expect_fail in scenario.yaml) are listed, not fatal.
set -uo pipefail
pgt=$1 scenarios=$2 out=$3
seeds=(1 2 3)
rm -rf "$out"
"$pgt" suite "$scenarios" --seeds 1-3 -j 2 --out "$out" --cache "$out.cache"
status=$?
echo "pgt suite exit code: $status"
if ((status == 2)); then echo "a scenario could not run"; exit 1; fi
if ((status == 1)); then echo "a check failed unexpectedly (see the table above)"; exit 1; fi
for f in "$out/summary.json" "$out/junit.xml" "$out/report.html"; do
  [[ -s $f ]] || { echo "missing $f"; exit 1; }
done
for dir in "$scenarios"/*/; do
  name=$(basename "$dir")
  [[ -f $dir/scenario.yaml ]] || continue
  for seed in "${seeds[@]}"; do
    for f in metrics.json frames.csv report.html panels.mp4; do
      [[ -s $out/$name/seed_$seed/$f ]] || { echo "missing $out/$name/seed_$seed/$f"; exit 1; }
    done
  done
done
exit 0
