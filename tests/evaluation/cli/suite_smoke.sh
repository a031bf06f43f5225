#!/usr/bin/env bash
# CTest's end-to-end run: `pgt suite` over every scenario, with reports. Fails when the suite
# cannot run a scenario (exit 2) or an output is missing; check results (exit 0 or 1) are
# printed for the log, and the JUnit file is there for CI systems to read.
set -uo pipefail
pgt=$1 scenarios=$2 out=$3
rm -rf "$out"
"$pgt" suite "$scenarios" --out "$out"
status=$?
echo "pgt suite exit code: $status"
if ((status == 2)); then echo "a scenario could not run"; exit 1; fi
for f in "$out/summary.json" "$out/junit.xml"; do
  [[ -s $f ]] || { echo "missing $f"; exit 1; }
done
for dir in "$scenarios"/*/; do
  name=$(basename "$dir")
  [[ -f $dir/scenario.yaml ]] || continue
  for f in metrics.json frames.csv report.html panels.mp4; do
    [[ -s $out/$name/$f ]] || { echo "missing $out/$name/$f"; exit 1; }
  done
done
exit 0
