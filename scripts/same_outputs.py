#!/usr/bin/env python3
"""Checks that two output folders of pgt (run, suite or sweep) hold the same results.

    scripts/same_outputs.py BASE NEW

For refactors that must not change behaviour. JSON files are compared as parsed values, with
wall-clock figures left out (timing_ms, seconds, timing_ms_total, *_ms); CSV and other text files
byte for byte, except the timing columns of frames.csv-like tables and files that embed timings
(report.html, timing.png, the sweep's plots) and the header comment netconvert writes into a
generated world's net (its time and the temporary folder it ran in). Exit 0 when the same, 1 with
the differences listed.
"""
import json
import pathlib
import sys

SKIP_NAMES = {"report.html", "timing.png", "run.log", "compare.html"}
TIMING_KEYS = ("timing_ms", "seconds", "timing_ms_total", "wall_s")


def strip_timings(value):
    if isinstance(value, dict):
        return {k: strip_timings(v) for k, v in value.items()
                if not (k in TIMING_KEYS or k.endswith("_ms") or k.startswith("timing"))}
    if isinstance(value, list):
        return [strip_timings(v) for v in value]
    return value


def csv_without_timings(text):
    lines = text.splitlines()
    if not lines:
        return lines
    header = lines[0].split(",")
    keep = [i for i, name in enumerate(header) if not (name.endswith("_ms") or name.startswith("timing"))]
    return [",".join(row.split(",")[i] for i in keep if i < len(row.split(","))) for row in lines]


def without_leading_comment(text):
    """An XML file without its first comment (netconvert's header: the time it ran, its input paths)."""
    start = text.find("<!--")
    end = text.find("-->", start)
    return text if start < 0 or end < 0 else text[:start] + text[end + 3:]


def main(base, new):
    base, new = pathlib.Path(base), pathlib.Path(new)
    differences = []
    files = sorted({p.relative_to(base) for p in base.rglob("*") if p.is_file()} |
                   {p.relative_to(new) for p in new.rglob("*") if p.is_file()})
    for rel in files:
        a, b = base / rel, new / rel
        if rel.name in SKIP_NAMES or rel.suffix in (".mp4", ".png") and "plots" in rel.parts:
            continue
        if not a.exists() or not b.exists():
            differences.append(f"{rel}: only in {'NEW' if not a.exists() else 'BASE'}")
            continue
        if rel.suffix == ".json":
            if strip_timings(json.loads(a.read_text())) != strip_timings(json.loads(b.read_text())):
                differences.append(f"{rel}: JSON differs")
        elif rel.suffix == ".csv":
            if csv_without_timings(a.read_text()) != csv_without_timings(b.read_text()):
                differences.append(f"{rel}: CSV differs")
        elif rel.name.endswith(".net.xml"):
            if without_leading_comment(a.read_text()) != without_leading_comment(b.read_text()):
                differences.append(f"{rel}: net differs")
        elif a.read_bytes() != b.read_bytes() and rel.suffix != ".mp4":
            differences.append(f"{rel}: bytes differ")
    for d in differences:
        print(d)
    print(f"{len(files)} files, {len(differences)} differ")
    return 1 if differences else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
