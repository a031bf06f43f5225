#!/usr/bin/env bash
# A/B timing of two versions of the tracker core (tracker/grid) on the benchmarks' urban scene,
# both in one process and interleaved frame by frame, so that their ratio holds on a shared host
# whose speed moves by 30 % from one minute to the next (separate runs cannot show 5 %).
#
#   scripts/ab_tracker.sh REV_A [REV_B] [CYCLES]
#
# REV_A, REV_B: git revisions (REV_B defaults to the working tree, uncommitted changes included);
# CYCLES: timed cycles after one pass of warm-up (default 400). Prints both sides' ms per cycle,
# B/A, and each side against the stream baseline (BM_ParticleStream's loop) of the same run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [[ $# -lt 1 || $# -gt 3 ]]; then
  echo "usage: scripts/ab_tracker.sh REV_A [REV_B] [CYCLES]" >&2
  exit 2
fi
rev_a="$1"
rev_b="${2:-}"
cycles="${3:-400}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# A version's tracker/grid, params (the declared parameters tracker_grid builds with, since they
# moved out of tracker/grid) and tests/(tracker/)grid sources, from git or from the working tree.
checkout() {
  local rev="$1" dest="$2"
  mkdir -p "$dest"
  if [[ -z "$rev" ]]; then
    cp -r "$root/tracker" "$root/params" "$root/tests" "$dest/"
  else
    git -C "$root" rev-parse --verify --quiet "$rev^{commit}" >/dev/null ||
      { echo "ab_tracker: '$rev' is not a git revision" >&2; exit 2; }
    local paths=(tracker/grid) p
    for p in params tests/tracker/grid tests/grid; do  # the tests moved to tests/tracker/grid
      git -C "$root" cat-file -e "$rev:$p" 2>/dev/null && paths+=("$p")
    done
    git -C "$root" archive "$rev" "${paths[@]}" | tar -x -C "$dest"
  fi
}
checkout "$rev_a" "$work/a"
checkout "$rev_b" "$work/b"

# Release flags of tracker_grid. Each side's own headers first; urban_scene.h from this tree for
# revisions older than it.
flags=(-O3 -DNDEBUG -ffp-contract=off -std=c++17 -I/usr/include/eigen3)
for side in a b; do
  src="$work/$side"
  includes=(-I"$src" -I"$src/tests/tracker/grid" -I"$src/tests/grid" -I"$root/tests/tracker/grid")
  pids=()
  for f in "$src"/tracker/grid/*.cpp "$src"/params/*.cpp; do
    [[ -e "$f" ]] || continue  # (no params/ before it moved out of tracker/grid)
    g++ "${flags[@]}" -Dpgt="pgt_$side" "${includes[@]}" -c "$f" -o "$work/${side}_$(basename "$(dirname "$f")")_$(basename "$f" .cpp).o" &
    pids+=($!)
  done
  g++ "${flags[@]}" -Dpgt="pgt_$side" -DPGT_AB_SIDE="$side" "${includes[@]}" \
    -c "$root/tests/tracker/grid/ab/tracker_ab_version.cpp" -o "$work/${side}_ab_version.o" &
  pids+=($!)
  for pid in "${pids[@]}"; do wait "$pid"; done  # (set -e: a failed compile stops here)
done
g++ "${flags[@]}" "$root/tests/tracker/grid/ab/tracker_ab_main.cpp" "$work"/*.o -o "$work/tracker_ab"
echo "A = ${rev_a}, B = ${rev_b:-working tree}"
"$work/tracker_ab" "$cycles"
