#!/usr/bin/env python3
"""The robustness table of docs/robustness.md from one-fault-at-a-time `pgt sweep` folders.

    scripts/robustness_table.py SWEEP_DIR... > table.md

Each SWEEP_DIR is a finished `pgt sweep` with one --param whose first value is the fault's
default (off), e.g. `--param camera.read_noise_grey=0,2,6`. For every fault strength the table gives
the headline metrics' change against that sweep's own baseline point (same scenario and seed), as
"value (change)"; over several seeds, the mean of each. Reads points/*/point.json and metrics.json.
"""
import json
import pathlib
import statistics
import sys

HEADLINE = [
    ("follow_leader", "objects.leader.speed_mae_kmh", "leader speed MAE km/h"),
    ("follow_leader", "objects.leader.speed_lag_frames", "leader lag frames"),
    ("crossing_135", "objects.crosser.orientation_motion_mean_deg", "crosser orient. mean °"),
    ("crossing_135", "objects.crosser.orientation_motion_std_deg", "crosser orient. std °"),
    ("crossing_135", "objects.crosser.speed_mae_all_kmh", "crosser speed MAE (all) km/h"),
    ("urban_mixed", "grid.dynamic_fpr", "urban dynamic FPR"),
    ("urban_mixed", "grid.dynamic_tpr", "urban dynamic TPR"),
]


def lookup(metrics, dotted):
    """metrics.json nests objects by id (ids may hold dots): try the flat key, then the nesting."""
    if dotted in metrics:
        return metrics[dotted]
    node = metrics
    parts = dotted.split(".")
    i = 0
    while i < len(parts):
        for j in range(len(parts), i, -1):
            key = ".".join(parts[i:j])
            if isinstance(node, dict) and key in node:
                node = node[key]
                i = j
                break
        else:
            return None
    return node if isinstance(node, (int, float)) else None


def read_sweep(folder):
    """{(param, value): {scenario: [metrics per seed]}} and the parameter's values in order."""
    points = {}
    key, values = None, []
    for point_json in sorted(folder.glob("points/*/point.json"), key=lambda p: int(p.parent.name)):
        point = json.loads(point_json.read_text())
        metrics = json.loads((point_json.parent / "metrics.json").read_text())
        key, v = point["params"][0]  # [[KEY, VALUE]]: one swept parameter
        if v not in values:
            values.append(v)
        scenario = pathlib.Path(point["scenario"]).name
        points.setdefault(v, {}).setdefault(scenario, []).append(metrics)
    return key, values, points


def number(x):
    if x is None:
        return "–"
    if abs(x) >= 100:
        return f"{x:.1f}"
    if abs(x) >= 1:
        return f"{x:.2f}"
    return f"{x:.3f}"


def mean_of(runs, metric):
    values = [lookup(m, metric) for m in runs]
    values = [v for v in values if isinstance(v, (int, float))]
    return statistics.mean(values) if values else None


def main(folders):
    header = "| fault | value | " + " | ".join(label for _, _, label in HEADLINE) + " |"
    print(header)
    print("|---|---:|" + "---:|" * len(HEADLINE))
    baseline_printed = False
    for folder in map(pathlib.Path, folders):
        key, values, points = read_sweep(folder)
        if not values:
            print(f"{folder}: no finished points", file=sys.stderr)
            continue
        base = points[values[0]]
        if not baseline_printed:
            cells = [number(mean_of(base.get(s, []), m)) for s, m, _ in HEADLINE]
            print(f"| none (baseline) | | " + " | ".join(cells) + " |")
            baseline_printed = True
        for v in values[1:]:
            cells = []
            for scenario, metric, _ in HEADLINE:
                now, then = mean_of(points[v].get(scenario, []), metric), mean_of(base.get(scenario, []), metric)
                if now is None:
                    cells.append("–" if then is None else "lost")
                elif then is None:
                    cells.append(number(now) + " (new)")
                else:
                    d = now - then
                    cells.append(f"{number(now)} ({'+' if d >= 0 else '−'}{number(abs(d))})")
            print(f"| `{key}` | {v} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
