#!/usr/bin/env bash
# scripts/track_sweep_summary.py on a sweep.csv of three points with known figures, and a folder
# without one (tests/scripts/CMakeLists.txt).
set -euo pipefail
script=$1 work=$2
rm -rf "$work"
mkdir -p "$work/sweep"
cat > "$work/sweep/sweep.csv" <<'CSV'
point,scenario,param.heading_deg,param.speed_kmh,seed,objects.target.track.speed_mae_all_kmh,objects.target.track.speed_mae_kmh,objects.target.track.speed_converge_frames,objects.target.track.orientation_mae_deg,objects.target.track.id_switches
0,crossing,0,25,1,1.0,0.5,4,1.0,0
1,crossing,90,25,1,3.0,1.5,,,1
2,crossing,0,50,1,2.0,1.0,10,2.0,0
CSV
out=$(python3 "$script" "$work/sweep" --by param.heading_deg)
expect() { grep -qF -- "$1" <<<"$out" || { echo "missing: $1"; echo "$out"; exit 1; }; }
expect "points: 3"
expect "speed_mae_all_kmh: median 2.00, mean 2.00, p90 3.00"
expect "speed_mae_kmh: median 1.00, mean 1.00"
expect "speed_converge_frames (never: 40): median 10.0, mean 18.0"   # the point that never converges counts 40
expect "orientation_mae_deg (never converged: 90): median 2.00, mean 31.00"
expect "id_switches: 1 in all"
expect "| param.heading_deg | speed_kmh=25 | speed_kmh=50 |"
expect "| 0 | 1.00 | 2.00 |"
expect "| 90 | 3.00 | – |"
# A folder without sweep.csv: one line naming it, exit 2.
status=0
python3 "$script" "$work/none" 2>"$work/err" >/dev/null || status=$?
[ "$status" -eq 2 ] || { echo "exit $status, not 2"; exit 1; }
grep -qF "$work/none/sweep.csv: no such file" "$work/err" || { cat "$work/err"; exit 1; }
[ "$(wc -l <"$work/err")" -eq 1 ]
