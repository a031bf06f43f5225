#!/usr/bin/env python3
"""docs/results.md against the scenarios it was made from (tests/docs/CMakeLists.txt).

Every check of every scenarios/*/scenario.yaml has its row in docs/results.md, and the row of an
expected failure carries the scenario's expect_fail text as it stands: the page is `pgt suite`'s
--markdown output, and it goes stale when a scenario's check or text changes without the suite
being run again (the command is on the page's first lines).
usage: results_doc_test.py SOURCE_DIR
"""
import re
import sys
from pathlib import Path

CHECK = re.compile(r"\{\s*metric:\s*([^,\s}]+)(.*?)\}", re.S)
EXPECT_FAIL = re.compile(r'expect_fail:\s*"([^"]*)"')


def checks_of(scenario_yaml):
    text = scenario_yaml.read_text()
    block = text.split("\nchecks:", 1)
    if len(block) < 2:
        return []
    body = re.split(r"\n(?=[A-Za-z_])", block[1], maxsplit=1)[0]  # up to the next top-level key
    out = []
    for m in CHECK.finditer(body):
        expect = EXPECT_FAIL.search(m.group(2))
        out.append((m.group(1), expect.group(1) if expect else None))
    return out


def main():
    root = Path(sys.argv[1])
    page = (root / "docs" / "results.md").read_text()
    rows = {}
    for line in page.splitlines():
        m = re.match(r"^\| ([a-z0-9_]+) \| `([^`]+)` \|.*\| ([^|]*) \|$", line)
        if m:
            rows[(m.group(1), m.group(2))] = m.group(3).strip()
    problems = []
    for yaml in sorted(root.glob("scenarios/*/scenario.yaml")):
        name = yaml.parent.name
        for metric, expect in checks_of(yaml):
            verdict = rows.get((name, metric))
            if verdict is None:
                problems.append(f"{name} {metric}: no row in docs/results.md")
            elif expect is not None and not verdict.endswith(expect):
                problems.append(f"{name} {metric}: docs/results.md has \"{verdict[:80]}...\", "
                                f"the scenario's expect_fail is \"{expect[:80]}...\"")
    if not rows:
        problems.append("docs/results.md: no check rows found")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} stale rows: run the suite command at the top of docs/results.md again")
        sys.exit(1)


if __name__ == "__main__":
    main()
