"""The test suite's cost, from a pytest JUnit file, as the generated section of docs/tests.md.

    python -m pytest -q -n 2 --junitxml=junit.xml
    python analysis/test_durations.py junit.xml [--page docs/tests.md]

Writes, between the page's `<!-- durations:start -->` and `<!-- durations:end -->` lines: the
machine (CPU model, cores), the run's wall time and outcome counts, the test seconds per file,
summed (the CPU the tests took, whichever worker ran them), and the 10 slowest tests.
"""

from __future__ import annotations

import argparse
import collections
import os
import platform
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import save_text  # noqa: E402

START, END = "<!-- durations:start -->", "<!-- durations:end -->"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def section(junit: Path) -> str:
    root = ET.parse(junit).getroot()
    suite = root if root.tag == "testsuite" else root.find("testsuite")
    cases = list(suite.iter("testcase"))
    per_file, rows = collections.Counter(), []
    for case in cases:
        name = f"{case.get('classname', '').replace('.', '/')}.py::{case.get('name')}"
        seconds = float(case.get("time", 0))
        per_file[case.get("classname", "").split(".")[-1]] += seconds
        rows.append((seconds, name))
    counts = {k: int(suite.get(k, 0)) for k in ("tests", "failures", "errors", "skipped")}
    lines = [f"Measured on {cpu_model()} ({os.cpu_count()} cores), Python {platform.python_version()}: "
             f"{counts['tests']} tests ({counts['skipped']} skipped, {counts['failures']} failed, {counts['errors']} "
             f"errors) in **{float(suite.get('time', 0)) / 60:.1f} min** wall; {sum(per_file.values()) / 60:.1f} min "
             "of test time summed over the workers.", "", "The 10 slowest tests:", "",
             "| seconds | test |", "|---:|---|"]
    lines += [f"| {s:.1f} | `{n}` |" for s, n in sorted(rows, reverse=True)[:10]]
    lines += ["", "Test seconds per file (the 15 largest):", "", "| seconds | file |", "|---:|---|"]
    lines += [f"| {s:.1f} | `{f}` |" for f, s in per_file.most_common(15)]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("junit", type=Path)
    ap.add_argument("--page", type=Path, default=Path(__file__).resolve().parents[1] / "docs" / "tests.md")
    args = ap.parse_args(argv)
    text = args.page.read_text()
    if START not in text or END not in text:
        print(f"test_durations: {args.page}: has no {START} … {END} section", file=sys.stderr)
        return 2
    head, rest = text.split(START, 1)
    save_text(f"{head}{START}\n{section(args.junit)}\n{END}{rest.split(END, 1)[1]}", args.page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
