#!/usr/bin/env python3
"""Summarises the object layer's track metrics over the points of one or more `pgt sweep` runs.

usage: scripts/track_sweep_summary.py SWEEP_DIR... [--object ID] [--by PARAM]

Reads each SWEEP_DIR/sweep.csv and prints, over all their points, the median, mean and 90th
percentile of objects.<ID>.track.speed_mae_all_kmh, the median and mean of its speed after the lag,
convergence frames and orientation after convergence (a point that never converges counts
`--never` frames, 40 by default, and its orientation 90 deg), and the id switches summed. With
--by PARAM (e.g. param.heading_deg) it prints speed_mae_all_kmh per value of PARAM as well, one
column per combination of the other swept parameters. docs/tracks.md, "Beyond the scenarios".
"""
import argparse
import csv
import statistics
import sys
from pathlib import Path


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def number(text):
    return float(text) if text not in ("", "nan", "inf", "-inf") else None


def fail(message):
    print(f"track_sweep_summary: {message}", file=sys.stderr)
    sys.exit(2)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    parser.add_argument("--object", default="target")
    parser.add_argument("--by")
    parser.add_argument("--never", type=float, default=40.0)
    args = parser.parse_args()

    rows = []
    for sweep in args.sweeps:
        path = sweep / "sweep.csv"
        if not path.is_file():
            fail(f"{path}: no such file")
        with path.open(newline="") as f:
            rows.extend(csv.DictReader(f))
    prefix = f"objects.{args.object}.track."
    key = prefix + "speed_mae_all_kmh"
    rows = [r for r in rows if number(r.get(key, "")) is not None]
    if not rows:
        fail(f"no point has {key}")

    mae_all = [number(r[key]) for r in rows]
    after_lag = [number(r.get(prefix + "speed_mae_kmh", "")) for r in rows]
    after_lag = [v for v in after_lag if v is not None]
    converge = [number(r.get(prefix + "speed_converge_frames", "")) for r in rows]
    converge = [args.never if v is None else v for v in converge]
    orientation = [number(r.get(prefix + "orientation_mae_deg", "")) for r in rows]
    orientation = [90.0 if v is None else v for v in orientation]
    switches = sum(number(r.get(prefix + "id_switches", "")) or 0 for r in rows)

    print(f"points: {len(rows)}")
    print(f"speed_mae_all_kmh: median {statistics.median(mae_all):.2f}, mean {statistics.mean(mae_all):.2f}, "
          f"p90 {percentile(mae_all, 0.9):.2f}")
    if after_lag:
        print(f"speed_mae_kmh: median {statistics.median(after_lag):.2f}, mean {statistics.mean(after_lag):.2f}")
    print(f"speed_converge_frames (never: {args.never:g}): median {statistics.median(converge):.1f}, "
          f"mean {statistics.mean(converge):.1f}")
    print(f"orientation_mae_deg (never converged: 90): median {statistics.median(orientation):.2f}, "
          f"mean {statistics.mean(orientation):.2f}")
    print(f"id_switches: {switches:g} in all")

    if args.by:
        swept = [c for c in rows[0] if c.startswith("param.") and c != args.by]
        columns = sorted({tuple(r.get(c, "") for c in swept) for r in rows})
        values = sorted({r.get(args.by, "") for r in rows}, key=lambda v: number(v) if number(v) is not None else 0)
        cell = {(r.get(args.by, ""), tuple(r.get(c, "") for c in swept)): number(r[key]) for r in rows}
        names = [" ".join(f"{c.split('.', 1)[1]}={v}" for c, v in zip(swept, col) if v) or "-" for col in columns]
        print()
        print(f"| {args.by} | " + " | ".join(names) + " |")
        print("|---:|" + "---:|" * len(columns))
        for v in values:
            cells = [cell.get((v, col)) for col in columns]
            print(f"| {v} | " + " | ".join("–" if c is None else f"{c:.2f}" for c in cells) + " |")


if __name__ == "__main__":
    main()
