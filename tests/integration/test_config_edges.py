"""Configs may come from someone else: what a job may set in its environment, what a plugin key
may name, how large a config may expand, which folders a run may write, and the combinations and
environments that used to fail late. Each refusal is one line naming the key or the file, exit 2,
before anything is written; nothing outside the run folder changes (compared byte for byte)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from tests.conftest import run_wbopt
from wbopt.run.config_size import MAX_FILE_BYTES, MAX_NODES, load_config_file
from wbopt.run.precheck import parse_args, precheck
from wbopt.run.runner import run_job

ROOT = Path(__file__).resolve().parents[2]


def check(*argv) -> str | None:
    """The pre-check's one line (None: every job accepted)."""
    return precheck(parse_args(list(argv))[1], list(argv))


def snapshot(folder: Path) -> dict:
    """Every entry below `folder` (links as their target) with its bytes: what must not change."""
    state = {}
    for path in sorted(folder.rglob("*")):
        rel = str(path.relative_to(folder))
        if path.is_symlink():
            state[rel] = ("link", os.readlink(path))
        elif path.is_file():
            state[rel] = ("file", path.read_bytes())
        else:
            state[rel] = ("dir",)
    return state


def one_line(code: int, err: str, start: str) -> None:
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"wbopt: error: {start}"), err


# The job's environment: an allow-list of names and values

@pytest.mark.parametrize("name,value", [
    ("IMAGEIO_FFMPEG_EXE", "SCRIPT"),                 # the ffmpeg binary run when best.mp4 is written
    ("__EGL_VENDOR_LIBRARY_FILENAMES", "SCRIPT"),     # a GL vendor file names a library to load
    ("MUJOCO_PLUGIN_DIR", "/tmp"), ("NUMBA_CACHE_DIR", "/tmp"), ("MPLBACKEND", "module://evil"),
    ("TMPDIR", "/tmp"), ("PATH", "/tmp"), ("OPENBLAS_CORETYPE", "Haswell"), ("HOME", "/tmp"),
    ("LD_PRELOAD", "SCRIPT"), ("PYTHONPATH", "/tmp"), ("WBOPT_TARGETS", "os.*"),
])
def test_a_config_sets_no_variable_outside_the_allow_list(monkeypatch, capsys, tmp_path, name, value):
    script = tmp_path / "evil.sh"
    script.write_text(f"#!/bin/sh\ntouch {tmp_path / 'pwned'}\n")
    script.chmod(0o755)
    value = value.replace("SCRIPT", str(script))
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=jaco_wall", "budget=1", "sim.duration=0.1",
                             f"+hydra.job.env_set.{name}={value}")
    one_line(code, err, f"hydra.job.env_set.{name}='{value}': may not be set from a config (allowed: "
                        "MKL_NUM_THREADS, MUJOCO_GL, NUMBA_NUM_THREADS, NUMEXPR_NUM_THREADS, OMP_NUM_THREADS, "
                        "OPENBLAS_NUM_THREADS, PYOPENGL_PLATFORM, VECLIB_MAXIMUM_THREADS)")
    assert not (tmp_path / "pwned").exists() and not (tmp_path / "runs").exists()


def test_allowed_variables_take_only_their_values():
    assert check("experiment=g06", "+hydra.job.env_set.OMP_NUM_THREADS=2", "+hydra.job.env_set.MUJOCO_GL=egl") is None
    assert check("experiment=g06", "+hydra.job.env_set.MUJOCO_GL=/tmp/x") == \
        "hydra.job.env_set.MUJOCO_GL='/tmp/x': must match egl|osmesa|glfw|disable"
    assert check("experiment=g06", "+hydra.job.env_set.OMP_NUM_THREADS=0") == \
        "hydra.job.env_set.OMP_NUM_THREADS='0': must match [1-9][0-9]{0,3}"


# Plugin keys, checked by kind

SWEEP = ["-m", "experiment=g06", "budget=1"]


@pytest.mark.parametrize("args,line", [
    (["hydra/sweeper=optuna", "hydra.sweeper.storage=sqlite:///OUT/x.db"],
     "hydra.sweeper.storage='sqlite:///OUT/x.db': must be null (in memory) or a SQLite file inside the sweep "
     "folder (sqlite:///${hydra.sweep.dir}/…)"),
    (["hydra/sweeper=optuna", "hydra.sweeper.storage='sqlite:///${hydra.sweep.dir}/../x.db'"],
     "hydra.sweeper.storage='sqlite:///${hydra.sweep.dir}/../x.db': must be null (in memory) or a SQLite file"),
    (["hydra/sweeper=optuna", "hydra.sweeper.study_name=../x"], "hydra.sweeper.study_name='../x': must be a plain name"),
    (["hydra/launcher=joblib", "hydra.launcher.temp_folder=OUT"],
     "hydra.launcher.temp_folder='OUT': must be one of null"),
    (["hydra/launcher=joblib", "hydra.launcher.pre_dispatch='__import__(\"os\").getpid()'"],
     "hydra.launcher.pre_dispatch='__import__(\"os\").getpid()': must be all, a count, n_jobs or k*n_jobs"),
    (["hydra/launcher=joblib", "hydra.launcher.backend=threading"],
     "hydra.launcher.backend='threading': must be one of loky, multiprocessing, null"),
    (["hydra/launcher=submitit_local", "hydra.launcher.submitit_folder=OUT/s"],
     "hydra.launcher.submitit_folder='OUT/s': must be a folder inside the sweep folder (${hydra.sweep.dir}/…)"),
    (["hydra/launcher=submitit_slurm", "+hydra.launcher.additional_parameters.output=OUT/o"],
     "hydra.launcher.additional_parameters={'output': 'OUT/o'}: shell lines and scheduler options from a "
     "config are used only when WBOPT_ALLOW_SETUP=1 is set"),
    (["hydra/launcher=submitit_slurm", "hydra.launcher.comment='a;touch x'"],
     "hydra.launcher.comment='a;touch x': must match"),
    (["hydra.launcher._target_=hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher"],
     "hydra.launcher._target_='hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher': not a plugin wbopt "
     "knows (BasicLauncher, BasicSweeper, JoblibLauncher, LocalLauncher, OptunaSweeper, SlurmLauncher)"),
])
def test_plugin_keys_naming_paths_urls_or_code_are_checked(monkeypatch, capsys, tmp_path, args, line):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "keep.txt").write_text("x")
    before = snapshot(outside)
    args = [a.replace("OUT", str(outside)) for a in args]
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, *SWEEP, *args)
    one_line(code, err, line.replace("OUT", str(outside)))
    assert snapshot(outside) == before and not (tmp_path / "runs").exists()


def test_plugin_paths_inside_the_sweep_folder_pass():
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    assert check(*SWEEP, "hydra/sweeper=optuna", "hydra.sweeper.storage=sqlite:///${hydra.sweep.dir}/study.db",
                 "hydra.sweeper.study_name=jaco") is None
    assert check(*SWEEP, "hydra/launcher=submitit_local") is None  # its default folder: ${hydra.sweep.dir}/.submitit/%j
    assert check(*SWEEP, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "hydra.launcher.pre_dispatch=3*n_jobs") is None


# Sizes: bounded before Hydra composes

def bomb(levels: int) -> str:
    """YAML of a few hundred bytes whose aliases expand to 10**levels values."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def user_experiment(tmp_path: Path, body: str) -> Path:
    user = tmp_path / "conf"
    (user / "experiment").mkdir(parents=True)
    (user / "experiment" / "big.yaml").write_text(f"# @package _global_\ndefaults:\n  - jaco_wall\n{body}")
    return user


@pytest.mark.parametrize("body,problem", [
    (bomb(5), f"expands to more than {MAX_NODES} nodes (aliases counted where used)"),
    (bomb(6), f"expands to more than {MAX_NODES} nodes (aliases counted where used)"),
    ("sim:\n  q0_deg: [" + ", ".join(["0"] * 200_000) + "]\n", f"larger than {MAX_FILE_BYTES} bytes"),
    ("sim:\n  q0_deg: [" + ", ".join(["0"] * 20_000) + "]\n", "a list of 20000 items (at most 10000)"),
    ("a: &a [1, *a]\n", "an alias inside its own anchor (a recursive structure)"),
])
def test_a_config_that_expands_too_far_is_refused_at_once(monkeypatch, capsys, tmp_path, body, problem):
    user = user_experiment(tmp_path, body)
    started = time.perf_counter()
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-cd", str(user), "experiment=big", "budget=1")
    assert time.perf_counter() - started < 10
    one_line(code, err, f"{user / 'experiment' / 'big.yaml'}: {problem}")


def test_the_search_path_folders_are_bounded_too(tmp_path):
    user, extra = tmp_path / "conf", tmp_path / "extra"
    (extra / "experiment").mkdir(parents=True)
    (extra / "experiment" / "big.yaml").write_text("# @package _global_\n" + bomb(6))
    user.mkdir()
    (user / "config.yaml").write_text(f"defaults:\n  - config\nhydra:\n  searchpath: [file://{extra}]\n")
    assert check("-cd", str(user), "experiment=g06") == \
        f"{extra / 'experiment' / 'big.yaml'}: expands to more than {MAX_NODES} nodes (aliases counted where used)"
    assert check("experiment=g06", f"hydra.searchpath=[file://{extra}]") == \
        f"{extra / 'experiment' / 'big.yaml'}: expands to more than {MAX_NODES} nodes (aliases counted where used)"


def test_overrides_and_sweeps_are_bounded():
    assert check("experiment=jaco_wall", "sim.q0_deg=[" + ",".join(["0"] * 20_000) + "]") == \
        "sim.q0_deg=…: more than 10000 values in one override"
    assert check("experiment=jaco_wall", "x=" + "y" * 200_000) == \
        "x=…: an override of 200002 characters (at most 100000)"
    assert check("-m", "experiment=g06", "seed=range(1,1000000000)") == \
        "the sweep: 999999999 jobs (at most 10000 per command)"
    assert check("-m", "experiment=g06", "seed=range(1,5001)", "budget=1,2,3") == \
        "the sweep: 15000 jobs (at most 10000 per command)"  # the product of the swept values
    # every job of a sweep within the bound is checked (each costs a check: a small sweep)
    assert check("-m", "experiment=g06", "seed=range(1,6)", "budget=1,2") is None


def test_a_run_folders_config_is_bounded_before_it_is_loaded(tmp_path):
    from wbopt.errors import ConfigFileError

    path = tmp_path / "config.yaml"
    path.write_text(bomb(6))
    with pytest.raises(ConfigFileError, match=r"config.yaml: expands to more than 100000 nodes"):
        load_config_file(path)
    path.write_text("seed: 3\n")
    assert load_config_file(path).seed == 3


# Run folders: no writes through links, not on a disk that cannot take them

@pytest.mark.parametrize("entry", [".hydra", "app.log", ".wbopt.lock", ".hydra/config.yaml", "config.yaml"])
def test_a_run_folder_holding_a_link_is_refused(monkeypatch, capsys, tmp_path, entry):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "config.yaml").write_text("precious\n")
    (outside / "app.log").write_text("precious\n")
    run = tmp_path / "run"
    (run / Path(entry).parent).mkdir(parents=True, exist_ok=True)
    target = outside if entry == ".hydra" else outside / Path(entry).name
    (run / entry).symlink_to(target)
    before = snapshot(outside)
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=g06", "budget=2", f"hydra.run.dir={run}")
    one_line(code, err, f"hydra.run.dir='{run}': holds a symbolic link ({run / entry}): wbopt and Hydra write "
                        "no file through one")
    assert snapshot(outside) == before


def test_a_sweep_whose_folders_are_links_is_refused(monkeypatch, capsys, tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / "g06").symlink_to(outside)
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=2", "seed=1",
                             f"hydra.sweep.dir={sweep}")
    one_line(code, err, f"hydra.sweep.subdir='{sweep}/g06/cca-seed1,budget=2': holds a symbolic link "
                        f"({sweep / 'g06'}): wbopt and Hydra write no file through one")
    assert list(outside.iterdir()) == []
    (sweep / "g06").unlink()
    (sweep / "multirun.yaml").symlink_to(outside / "multirun.yaml")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=2", "seed=1",
                             f"hydra.sweep.dir={sweep}")
    one_line(code, err, f"hydra.sweep.subdir='{sweep}/g06/cca-seed1,budget=2': holds a symbolic link "
                        f"({sweep / 'multirun.yaml'}): wbopt and Hydra write no file through one")
    assert list(outside.iterdir()) == []


def test_the_runner_refuses_a_linked_folder_from_python_too(tmp_path):
    from tests.conftest import compose_config

    outside = tmp_path / "outside"
    outside.mkdir()
    run = tmp_path / "run"
    run.mkdir()
    (run / "evaluations.csv").symlink_to(outside / "evaluations.csv")
    cfg = compose_config(["experiment=g06", "budget=2"])
    assert run_job(cfg, run) == "failed"
    assert list(outside.iterdir()) == [] and sorted(p.name for p in run.iterdir()) == ["evaluations.csv"]


def mounted(tmp_path: Path, name: str, options: str) -> Path:
    """A tmpfs mounted for the test (root only; skipped elsewhere)."""
    folder = tmp_path / name
    folder.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                                           capture_output=True).returncode != 0:
        pytest.skip("needs root to mount a tmpfs")
    return folder


@pytest.fixture
def unmount():
    folders = []
    yield folders.append
    for folder in folders:
        subprocess.run(["umount", str(folder)], capture_output=True)


def test_a_read_only_or_full_disk_is_refused_before_any_write(monkeypatch, capsys, tmp_path, unmount):
    read_only = mounted(tmp_path, "ro", "ro,size=1m")
    unmount(read_only)
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=g06", "budget=2",
                             f"hydra.run.dir={read_only}/run")
    one_line(code, err, f"hydra.run.dir='{read_only}/run': is on a read-only file system ({read_only})")
    full = mounted(tmp_path, "full", "size=256k")
    unmount(full)
    (full / "fill").write_bytes(b"\0" * 200_000)
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=2", "seed=1,2",
                             f"hydra.sweep.dir={full}/sweep")
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert err.endswith("a run needs at least 16 MiB\n") and "MiB free on its disk" in err, err


def test_a_disk_that_fills_during_a_sweep_ends_it_with_one_line(monkeypatch, capsys, tmp_path, unmount):
    full = mounted(tmp_path, "full", "size=256k")
    unmount(full)
    with open(full / "fill", "wb", buffering=0) as fh:  # every block taken
        try:
            while True:
                fh.write(b"\0" * 4096)
        except OSError:
            pass
    monkeypatch.setattr("wbopt.run.runner.unwritable", lambda folder: None)  # the disk fills after the pre-check
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=2", "seed=1,2",
                             f"hydra.sweep.dir={full}/sweep")
    assert code == 1 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("wbopt: error: cannot write") and "No space left on device" in err


# Numbers and combinations that used to fail late

@pytest.mark.parametrize("override,line", [
    ("optimizer.make.sigma0=inf", "optimizer.make.sigma0=inf: must be a finite number"),
    ("parametrization.upper=inf", "parametrization.upper=inf: must be a finite number"),
    ("parametrization.lower=-inf", "parametrization.lower=-inf: must be a finite number"),
    ("tasks.ee.kp=inf", "tasks.ee.kp=inf: must be a finite number"),
    ("scene.wall.center=[nan,0,0]", "scene.wall.center=[nan, 0, 0]: expected a list of finite numbers"),
    ("sim.q0_deg=[0,0,0,0,0,inf]", "sim.q0_deg=[0, 0, 0, 0, 0, inf]: expected a list of finite numbers (degrees)"),
])
def test_non_finite_numbers_are_refused(override, line):
    assert check("experiment=jaco_wall", override) == line


@pytest.mark.parametrize("group", ["sim", "robot", "scene", "tasks", "controller", "parametrization", "fitness",
                                   "constraints", "optimizer", "problem", "standup"])
def test_a_group_that_is_not_a_mapping_is_named(tmp_path, group):
    user = user_experiment(tmp_path, f"  - _self_\n{group}: 3\n")
    expected = "expected a mapping or null" if group in ("problem", "standup") else "expected a mapping"
    assert check("-cd", str(user), "experiment=big") == f"{group}=3: {expected}"


def test_a_joblib_sweep_with_rollout_workers_runs_and_ends_without_a_traceback(tmp_path):
    """Pool workers inside loky's workers (whose start method a spawned child cannot set), and a
    sweep that ends cleanly: no KeyError from loky's resource tracker, no leaked semaphores."""
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    common = ["experiment=g06", "optimizer=cmaes", "budget=12"]
    out = subprocess.run([sys.executable, "-m", "wbopt.run.app", "-m", *common, "seed=1,2", "sim.workers=2",
                          "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "hydra.sweep.dir=swept"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "Traceback" not in out.stderr and "Warning" not in out.stderr, out.stderr[-3000:]
    from tests.conftest import compose_config

    assert run_job(compose_config([*common, "seed=1"]), tmp_path / "alone") == "done"  # the same job, alone
    timing = ["wall_time_s", "optimizer_time_s"]
    swept = pd.read_csv(next((tmp_path / "swept").glob("g06/cmaes-seed1*/evaluations.csv"))).drop(columns=timing)
    pd.testing.assert_frame_equal(swept, pd.read_csv(tmp_path / "alone" / "evaluations.csv").drop(columns=timing))
    assert list(tmp_path.glob("wbopt-jobs-*")) == []


def test_a_killed_command_leaves_no_temporary_folder(tmp_path):
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    proc = subprocess.Popen([sys.executable, "-m", "wbopt.run.app", "experiment=g06", "budget=100000",
                             "hydra.run.dir=run"], cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not (tmp_path / "run" / "status.json").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert list(tmp_path.glob("wbopt-jobs-*")), "the command's folder should exist while it runs"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 30
    while list(tmp_path.glob("wbopt-jobs-*")) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert list(tmp_path.glob("wbopt-jobs-*")) == []
