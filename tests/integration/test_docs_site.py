"""The documentation site builds with warnings as errors (broken links, pages missing from the nav)."""

import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def nav_pages(nav) -> list[str]:
    if isinstance(nav, str):
        return [nav]
    if isinstance(nav, dict):
        return [p for v in nav.values() for p in nav_pages(v)]
    return [p for item in nav for p in nav_pages(item)]


def test_every_docs_page_is_in_the_nav():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    pages = sorted(p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md"))
    assert sorted(nav_pages(config["nav"])) == pages


def test_the_site_builds_strictly(tmp_path):
    out = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-f", str(ROOT / "mkdocs.yml"),
                          "-d", str(tmp_path / "site")], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert (tmp_path / "site" / "index.html").is_file() and (tmp_path / "site" / "results" / "jaco" / "index.html").is_file()


def test_the_durations_section_is_generated_from_a_junit_file(tmp_path):
    import runpy
    import sys as _sys

    junit = tmp_path / "junit.xml"
    junit.write_text('<testsuites><testsuite tests="3" failures="0" errors="0" skipped="1" time="90.0">'
                     '<testcase classname="tests.test_a" name="test_x" time="50.5"/>'
                     '<testcase classname="tests.test_a" name="test_y" time="10.0"/>'
                     '<testcase classname="tests.test_b" name="test_z" time="2.0"><skipped/></testcase>'
                     '</testsuite></testsuites>')
    page = tmp_path / "tests.md"
    page.write_text("# T\n\n<!-- durations:start -->\nold\n<!-- durations:end -->\ntail\n")
    argv = _sys.argv
    try:
        _sys.argv = ["test_durations.py", str(junit), "--page", str(page)]
        try:
            runpy.run_path(str(ROOT / "analysis" / "test_durations.py"), run_name="__main__")
        except SystemExit as stop:
            assert stop.code == 0
    finally:
        _sys.argv = argv
    text = page.read_text()
    assert "old" not in text and text.endswith("<!-- durations:end -->\ntail\n")
    assert "3 tests (1 skipped, 0 failed, 0 errors) in **1.5 min** wall; 1.0 min of test time" in text
    assert "| 50.5 | `tests/test_a.py::test_x` |" in text and "| 60.5 | `test_a` |" in text


def test_the_code_passes_ruff():
    """ruff's checks as configured in pyproject.toml (pyflakes, bugbear, pycodestyle's errors)."""
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "--output-format", "concise", str(ROOT)],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stdout[-3000:]
