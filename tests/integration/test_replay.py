"""Replay: a run's best re-simulated and rendered offscreen (MuJoCo, EGL) to best.mp4 and a filmstrip."""

import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import run_wbopt
from wbopt.errors import ConfigError


def app_run(monkeypatch, capsys, folder, args) -> "Path":  # noqa: F821
    """`wbopt ARGS hydra.run.dir=FOLDER` in-process; the run folder."""
    code, _, err = run_wbopt(monkeypatch, capsys, folder.parent, *args, f"hydra.run.dir={folder}")
    assert code == 0, err[-2000:]
    return folder


@pytest.mark.parametrize("experiment", ["jaco_wall", "icub_one_hand", "icub_standup_handtuned"])
def test_the_video_shows_the_robot_moving(tmp_path, monkeypatch, capsys, experiment):
    """replay_run renders the run's best itself (the run's own video is switched off)."""
    import imageio.v2 as imageio

    from wbopt.run.replay import replay_run

    seconds, fps = (4.0, 5) if experiment == "icub_standup_handtuned" else (2.0, 10)
    if experiment == "icub_standup_handtuned":  # the floating iCub rising from its seat, MuJoCo's rollout
        args = [f"experiment={experiment}", f"standup.duration={seconds}"]
    else:
        args = [f"experiment={experiment}", "budget=3", f"sim.duration={seconds}"]
    folder = app_run(monkeypatch, capsys, tmp_path / experiment, [*args, "video=false"])
    assert not (folder / "best.mp4").exists()
    info = replay_run(folder, fps=fps, width=160, height=120, frames=4)
    assert info["frames"] == 21 and info["seconds"] == pytest.approx(seconds, abs=0.011)  # t = 0, 1/fps, …, T
    reader = imageio.get_reader(folder / "best.mp4", format="FFMPEG")
    frames = np.stack([f for f in reader])
    meta = reader.get_meta_data()
    reader.close()
    assert frames.shape == (21, 120, 160, 3) and meta["fps"] == fps and meta["duration"] > 1.5
    first, last = frames[0].astype(float), frames[-1].astype(float)
    for frame in (first, last):  # not blank: sky, floor, robot and obstacle make a spread of colours
        assert frame.std() > 20 and len(np.unique(frame.reshape(-1, 3) // 32, axis=0)) >= 4
    moved = np.abs(first - last).max(axis=2) > 40  # pixels whose colour changed a lot
    assert moved.mean() > 0.002, "the robot should move between the first and the last frame"
    strip = imageio.imread(folder / "best_filmstrip.png")
    assert strip.shape == (120, 4 * 160 + 3 * 4, 3)


def test_replay_refuses_an_analytic_run_in_one_line(tmp_path, monkeypatch, capsys):
    from wbopt.run.replay import main

    folder = app_run(monkeypatch, capsys, tmp_path / "g06", ["experiment=g06", "budget=2"])
    code = main([str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and err.strip().splitlines() == [  # skipped, and nothing else to replay
        f"replay: {folder}/config.yaml: experiment_name='g06': an analytic problem has no motion to replay"]
    assert main([str(tmp_path / "nothing")]) == 2


def test_render_settings_are_checked():
    from wbopt.run.replay import Replay, filmstrip, render_motion

    with pytest.raises(ConfigError, match="--fps=0"):
        render_motion(None, [0, 1], np.zeros((2, 1)), fps=0)
    with pytest.raises(ConfigError, match="--frames=0"):
        filmstrip(Replay(np.zeros((3, 8, 8, 3), np.uint8), np.arange(3.0)), 0)


def test_a_run_ends_with_its_video_unless_switched_off_and_a_machine_without_gl_only_warns(tmp_path, monkeypatch,
                                                                                           capsys):
    """On and off in-process; the machine without GL is a process whose MUJOCO_GL names no usable backend."""
    import json
    import os

    base = ["experiment=jaco_wall", "budget=2", "sim.duration=0.3"]
    on = app_run(monkeypatch, capsys, tmp_path / "on", base)
    off = app_run(monkeypatch, capsys, tmp_path / "off", [*base, "video=false"])
    assert (on / "best.mp4").stat().st_size > 0 and (on / "best_filmstrip.png").is_file()
    assert not (off / "best.mp4").exists() and not (off / "best_filmstrip.png").exists()
    digests = {json.loads((d / "status.json").read_text())["config_digest"] for d in (on, off)}
    assert len(digests) == 1  # the video changes no result: same run id
    env = {**os.environ, "MUJOCO_GL": "glfw", "DISPLAY": ""}  # no display, no offscreen context
    no_gl = tiny_run_args(tmp_path / "nogl", base, env=env, want_stderr=True)
    folder, err = no_gl
    assert (folder / "best.json").is_file() and not (folder / "best.mp4").exists()
    assert "no video of the best motion (video=false turns it off)" in err


def tiny_run_args(folder, args, env=None, want_stderr=False):
    out = subprocess.run([sys.executable, "-m", "wbopt.run.app", *args, f"hydra.run.dir={folder}"],
                         capture_output=True, text=True, timeout=600, env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    return (folder, out.stderr + out.stdout) if want_stderr else folder
