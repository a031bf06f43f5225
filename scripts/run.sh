#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the default scenario (follow_leader) end to
# end and writes its report. Any arguments are passed to `pgt run` (e.g. --frames 100).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
scenario=${PGT_SCENARIO:-scenarios/follow_leader}
out=out/$(basename "$scenario")
status=0
build/pgt run "$scenario" --out "$out" "$@" || status=$?
if [[ -f $out/report.html ]]; then echo "report: $out/report.html"; fi
exit $status
