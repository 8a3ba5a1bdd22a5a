"""Crashes and concurrency as they happen: SIGKILLs of the whole sweep at random
moments, sequential and joblib, then a rerun: no run lost or duplicated, tables identical to an
uninterrupted sweep, no stray files, no orphan worker; two identical sweeps at once do each job once."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from tests.conftest import run_wbopt
from wbopt.run.tables import TIMING_COLUMNS

# No video: rendering is not what a kill is about, and the folders and digests do not depend on it.
ARGS = ["-m", "experiment=jaco_wall", "budget=200", "sim.duration=0.2", "seed=1,2", "video=false"]
JOBLIB = ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]


def start(cwd: Path, *extra) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "wbopt.run.app", *ARGS, *extra], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().split()[2] == "Z")


def tables(root: Path) -> dict:
    return {p.parent.name: pd.read_parquet(p).drop(columns=TIMING_COLUMNS)
            for p in sorted(root.rglob("evaluations.parquet"))}


def logged(root: Path, seen: dict) -> int:
    """Evaluations the runs below root have checkpointed so far; a table is read again only once
    it has been replaced (`seen`: path -> (inode, mtime, rows)), so that polling costs next to nothing."""
    total = 0
    for p in root.rglob("evaluations.parquet"):
        try:
            st = p.stat()
            stamp = (st.st_ino, st.st_mtime_ns)
            if seen.get(p, (None, None, 0))[:2] != stamp:
                seen[p] = (*stamp, len(pd.read_parquet(p)))
            total += seen[p][2]
        except Exception:  # noqa: BLE001 - replaced while read
            pass
    return total


def test_sigkills_at_random_moments_lose_nothing_and_leave_nothing(tmp_path, monkeypatch, capsys):
    """The first kill falls in the start-up of a joblib sweep (its workers still importing), the
    other two at random points of the sweep's progress (400 evaluations in all), each after the
    killed command has checkpointed something of its own: sequential, then joblib. The
    uninterrupted sweep and the rerun that finishes the killed one run in-process."""
    ref, work = tmp_path / "ref", tmp_path / "work"
    ref.mkdir(), work.mkdir()
    for plot in ("convergence_plot", "rollout_plot"):  # in this process: no figure is compared
        monkeypatch.setattr(f"wbopt.run.plots.{plot}", lambda *a, **k: None)
    assert run_wbopt(monkeypatch, capsys, ref, *ARGS)[0] == 0
    seen = {}
    rng = np.random.default_rng(13)
    marks = sorted(rng.choice(np.arange(50, 300, 25), size=2, replace=False))  # the last 100 left to finish
    for i, launcher in enumerate([JOBLIB, [], JOBLIB]):
        proc = start(work, *launcher)
        deadline = time.time() + 120
        if i == 0:  # the reaper, then loky's processes: killed while they start
            while len(children(proc.pid)) < 3 and proc.poll() is None and time.time() < deadline:
                time.sleep(0.05)
        else:
            target = max(marks[i - 1], logged(work, seen) + 1)  # progress of this command, not of the one before
            while logged(work, seen) < target and proc.poll() is None and time.time() < deadline:
                time.sleep(0.05)
        workers = children(proc.pid)
        assert proc.poll() is None, "the sweep ended before its kill"
        assert len(workers) >= (3 if launcher else 1), workers
        os.kill(proc.pid, signal.SIGKILL)  # the parent only: its workers get no chance to clean up
        proc.wait()
        deadline = time.time() + 10
        while any(alive(w) for w in workers) and time.time() < deadline:
            time.sleep(0.2)
        assert not any(alive(w) for w in workers), "a worker outlived its killed parent"
    assert run_wbopt(monkeypatch, capsys, work, *ARGS)[0] == 0
    expected, got = tables(ref), tables(work)
    assert sorted(got) == sorted(expected) and len(got) == 2  # no run lost, none duplicated
    for name in expected:
        pd.testing.assert_frame_equal(expected[name], got[name])
        folder = next(work.rglob(name))
        assert not list(folder.glob(".*.tmp")) and not (folder / "checkpoint.npz").exists()
        for f in ("best.json", "constraints.csv"):
            assert (folder / f).read_text() == (next(ref.rglob(name)) / f).read_text()


def test_two_identical_sweeps_at_once_run_each_job_once_and_a_reordered_one_none(tmp_path, monkeypatch, capsys):
    """The two at once are commands of their own; the reordered one runs in-process."""
    args = ["seed=1,2,3", "budget=12"]
    a, b = start(tmp_path, *args), start(tmp_path, *args)
    out = a.communicate(timeout=300)[0] + b.communicate(timeout=300)[0]
    assert a.returncode == 0 and b.returncode == 0, out[-3000:]
    assert out.count(" evaluations, best φ = ") == 3, out[-3000:]  # each of the 3 jobs ran in one sweep only
    assert out.count("skipping") == 3
    for df in tables(tmp_path).values():
        assert len(df) == 12 and df["eval"].tolist() == list(range(1, 13))
    # folders are named by config, not by job number
    code, out, _ = run_wbopt(monkeypatch, capsys, tmp_path, *ARGS, "seed=3,1,2", "budget=12")
    assert code == 0 and out.count("already done, skipping") == 3 and len(tables(tmp_path)) == 3


REAPED = """
import subprocess, sys, time
from wbopt.run.lifetime import start_reaper
old = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])  # before the reaper: not its business
start_reaper()
new = [subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"]) for _ in range(2)]
print(old.pid, *[p.pid for p in new], flush=True)
time.sleep(60)
"""


def test_the_reaper_kills_what_started_after_it_when_its_process_is_killed(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", REAPED], stdout=subprocess.PIPE, text=True)
    old, *new = map(int, proc.stdout.readline().split())
    time.sleep(0.6)  # the reaper records every 0.2 s
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.time() + 5
    while any(alive(p) for p in new) and time.time() < deadline:
        time.sleep(0.1)
    assert not any(alive(p) for p in new) and alive(old)
    os.kill(old, signal.SIGKILL)
