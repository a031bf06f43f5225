#!/usr/bin/env bash
# Runs libFuzzer targets of tests/fuzz for a given time each, from their seed corpus.
#   scripts/fuzz.sh [--build DIR] [--seconds N] [--runs N] [--work DIR] [TARGET...]
# --build: a build folder configured with CXX=clang++ -DPGT_FUZZ=ON (scripts/sanitize.sh makes
# build-asan/); --seconds: time per target (default 60); --runs: stop each after N inputs instead;
# --work: where each target's growing corpus and any crash artifacts go (default DIR/fuzz_work).
# Exit 1 when a target found something (its artifact's path is printed), else 0. The source
# corpus (tests/fuzz/corpus/<target>/) is only read.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan seconds=60 runs="" work=""
targets=()
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ -n $work ]] || work=$build/fuzz_work
((${#targets[@]})) || targets=(fuzz_scenario_yaml fuzz_settings fuzz_sweep_plan fuzz_scene_mesh fuzz_tracker)
# Leaks in SUMO, Mesa and OpenCV are theirs, not findings (tests/sanitizers/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
status=0
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/$t
  [[ -x $exe ]] || { echo "fuzz.sh: $exe not built (configure with CXX=clang++ -DPGT_FUZZ=ON)" >&2; exit 2; }
  mkdir -p "$work/$t/corpus" "$work/$t/artifacts"
  limit=(-max_total_time="$seconds")
  [[ -z $runs ]] || limit=(-runs="$runs")
  log=$work/$t/fuzz.log
  set +e
  "$exe" "${limit[@]}" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
         -artifact_prefix="$work/$t/artifacts/" "$work/$t/corpus" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  # crash-, leak-, timeout- and oom- files are findings; slow-unit- files are libFuzzer's note of
  # the slowest input (a busy or paused machine makes them too), listed but not counted.
  found=$(find "$work/$t/artifacts" -maxdepth 1 -type f ! -name 'slow-unit-*' | wc -l)
  slow=$(find "$work/$t/artifacts" -maxdepth 1 -type f -name 'slow-unit-*' | wc -l)
  budget="$seconds s"
  [[ -z $runs ]] || budget="at most $runs runs"
  echo "$t: $execs executions ($budget), exit $rc, $found finding(s)$( ((slow == 0)) || echo ", $slow slow-unit note(s)")"
  if ((rc != 0 || found > 0)); then
    status=1
    grep -m1 -E 'ERROR|SUMMARY|runtime error|abort|refus|accepted' "$log" | sed 's/^/  /' || true
  fi
  ((rc == 0 && found == 0 && slow == 0)) || ls "$work/$t/artifacts" | sed "s|^|  $work/$t/artifacts/|"
done
exit $status
