"""The sweep report: one self-contained page that headless Chromium opens without errors, every
table with its rows, every image decoded and every video with a duration; a screenshot beside it."""

import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from wbopt.report import main as report


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Four short runs with their videos and the report, in-process (their output is pytest's to show)."""
    from wbopt.run.app import main as app

    root = tmp_path_factory.mktemp("sweep")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(root)
        mp.setattr(sys, "argv", ["wbopt", "-m", "experiment=jaco_wall", "optimizer=cca,cmaes", "seed=1,2", "budget=2",
                                 "sim.duration=0.5", f"hydra.sweep.dir={root}"])
        with pytest.raises(SystemExit) as stop:
            app()
    assert stop.value.code == 0
    assert report([str(root)]) == 0
    return root


def test_the_page_holds_every_table_figure_video_and_run(sweep):
    page = (sweep / "report.html").read_text()
    assert "src=\"file:" not in page and "src=\"/" not in page  # self-contained: data: URIs only
    assert len(re.findall(r"<table", page)) == 2  # the summary and the pairwise tests of jaco_wall
    assert len(re.findall(r'<img src="data:image/png;base64,', page)) == 1 + 2 * 3  # comparison + 3 per method
    assert len(re.findall(r'<video [^>]*src="data:video/mp4;base64,', page)) == 2  # each method's best run
    links = re.findall(r'<a href="([^"]+)/">seed (\d)</a>', page)
    assert sorted(s for _, s in links) == ["1", "1", "2", "2"] and all((sweep / h).is_dir() for h, _ in links)
    for name in ("summary.csv", "pairwise.csv", "summary.md"):
        assert (sweep / name).stat().st_size > 0


def test_a_folder_without_runs_is_one_line(tmp_path, capsys):
    assert report([str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == f"report: error: no finished runs below {tmp_path}"


def chromium():
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        if os.environ.get("WBOPT_REQUIRE_BROWSER"):  # .ci/run installs Debian's chromium and sets this
            pytest.fail("WBOPT_REQUIRE_BROWSER is set but no chromium is on PATH")
        pytest.skip("no chromium on PATH (Debian: apt-get install chromium)")
    return path


def test_headless_chromium_opens_the_report_without_errors(sweep, tmp_path):
    browser = chromium()
    flags = [browser, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={tmp_path / 'profile'}",
             "--virtual-time-budget=15000"]
    url = (sweep / "report.html").as_uri()
    dom = subprocess.run([*flags, "--dump-dom", url], capture_output=True, text=True, timeout=180).stdout
    found = re.search(r'<p id="selfcheck">([^<]*)</p>', dom)
    assert found, dom[-2000:]
    check = json.loads(found.group(1))
    assert check == {"images": 7, "broken_images": 0, "videos": 2, "videos_without_duration": 0,
                     "table_rows": [2, 1], "errors": []}, check
    shot = sweep / "report.png"
    subprocess.run([*flags, "--window-size=1280,3000", f"--screenshot={shot}", url], capture_output=True, timeout=180)
    assert shot.stat().st_size > 10_000
