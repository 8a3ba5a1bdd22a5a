"""The command line as users type it: `-m` anywhere, their own config folders, every sweep value
checked before the sweep, a failed job making the sweep fail, run folders that name what ran,
and a task type, a controller and an optimizer added from outside wbopt."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pandas as pd
import pytest
import yaml

from tests.conftest import run_wbopt
from wbopt.run.app import JOB_LOG_ENV, canonical_argv
from wbopt.run.precheck import parse_args

ROOT = Path(__file__).resolve().parents[2]
PANDA = ROOT / "examples" / "panda_wall"
NO_VIDEO = "video=false"  # the robot runs' replay video is not what is tested here (and not in the folder names)


def wbopt(*args, cwd, env=None, timeout=300):
    """The console script as its own process: one test per way it exits (0, 1 and 2)."""
    return subprocess.run([sys.executable, "-m", "wbopt.run.app", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


@pytest.fixture
def run(monkeypatch, capsys, tmp_path):
    """`wbopt ARGV` in this process, from tmp_path unless `cwd=`: (exit status, stdout, stderr)."""
    monkeypatch.delenv(JOB_LOG_ENV, raising=False)  # main sets it for its jobs: restored after the test

    def call(*argv, cwd=tmp_path):
        return run_wbopt(monkeypatch, capsys, cwd, *argv)
    return call


def one_error_line(code, out, err) -> str:
    assert code == 2, out[-2000:] + err[-2000:]
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err + out, err
    return lines[0]


def process(out) -> tuple[int, str, str]:
    return out.returncode, out.stdout, out.stderr


def run_folders(root) -> list[Path]:
    return sorted(p.parent.relative_to(root) for p in root.rglob("status.json"))


G06_SEEDS = [Path("runs/g06/cca-seed1,budget=2"), Path("runs/g06/cca-seed2,budget=2")]


MULTIRUN = [
    ["-m", "experiment=g06", "budget=2", "seed=1,2"],
    ["experiment=g06", "-m", "budget=2", "seed=1,2"],
    ["experiment=g06", "budget=2", "seed=1,2", "--multirun"],
    ["experiment=g06", "budget=2", "seed=1,2", "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
]


def test_multirun_flag_anywhere_and_folders_named_by_experiment_optimizer_seed(run, tmp_path):
    """Wherever the flag is, it is read and handed to Hydra first, the overrides in their order (what
    differs between the spellings); one spelling swept end to end here, the joblib one by the next test."""
    for argv in MULTIRUN:
        parser, args = parse_args(argv)
        handed_on = canonical_argv(parser, args, argv)
        overrides = [a for a in argv if a not in ("-m", "--multirun")]
        assert args.multirun and handed_on[0] in ("-m", "--multirun") and handed_on[1:] == overrides, argv
    code, _, err = run(*MULTIRUN[1])
    assert code == 0, err[-2000:]
    assert run_folders(tmp_path) == G06_SEEDS


def test_the_console_script_exits_0_after_a_joblib_sweep(tmp_path):
    """The real process: a sweep on the joblib launcher's worker processes, exit status 0, the same folders."""
    out = wbopt(*MULTIRUN[3], cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert run_folders(tmp_path) == G06_SEEDS


def test_run_folder_and_table_name_the_controller(run, tmp_path):
    code, _, err = run("experiment=lwr_table", "controller=ghc", "optimizer=handtuned", "optimizer.x0=lower",
                       "sim.duration=0.2", NO_VIDEO)
    assert code == 0, err[-2000:]
    run_dir = tmp_path / "runs/lwr_table/ghc-handtuned-seed1,optimizer.x0=lower,sim.duration=0.2"
    df = pd.read_parquet(run_dir / "evaluations.parquet")
    assert df["controller"].tolist() == ["ghc"] and df["run_id"].iloc[0].startswith("lwr_table-ghc-handtuned-seed1-")


@pytest.mark.parametrize("sweep,message", [
    ("seed=1,x", "wbopt: error: job #1 (experiment=g06 budget=2 seed=x): seed='x': must be an integer in [0, 4294967295]"),
    ("budget=2,0", "wbopt: error: job #1 (experiment=g06 budget=0): budget=0: must be an integer in [1, 10000000] (rollouts)"),
])
def test_every_value_of_a_sweep_is_checked_before_any_job_runs(run, tmp_path, sweep, message):
    args = ["experiment=g06", sweep] if sweep.startswith("budget") else ["experiment=g06", "budget=2", sweep]
    line = one_error_line(*run("-m", *args))
    assert line == message
    assert not (tmp_path / "runs").exists()


def test_a_bad_robot_value_in_the_second_job_stops_the_sweep(tmp_path):
    """The real process: exit status 2 and one line on stderr, after job #0 was composed and built."""
    line = one_error_line(*process(wbopt("-m", "experiment=jaco_wall", "sim.dt=0.01,-1", cwd=tmp_path)))
    assert line.startswith("wbopt: error: job #1 (experiment=jaco_wall sim.dt=-1): sim.dt=-1: must be a positive number")
    assert not (tmp_path / "runs").exists()


USER_EXPERIMENT = """\
# @package _global_
defaults:
  - jaco_wall
experiment_name: mine
budget: 2
sim:
  duration: 0.2
tasks:
  ee:
    frame: {frame}
"""

END_TO_END = "hydra.searchpath=[file://{d}]"


@pytest.mark.parametrize("spelling", ["--config-dir={d}", "--config-dir {d}", "-cd {d}", END_TO_END])
def test_a_users_config_folder_is_read_and_its_mistakes_named_in_one_line(run, tmp_path, spelling):
    """Every spelling: the folder is found (its mistake named) and handed on to Hydra's own parser;
    one of them runs the folder's experiment end to end."""
    user = tmp_path / "mine"
    (user / "experiment").mkdir(parents=True)
    (user / "experiment" / "mine.yaml").write_text(USER_EXPERIMENT.format(frame="no_such_frame"))
    flag = spelling.format(d=user).split(" ")
    line = one_error_line(*run(*flag, "experiment=mine"))
    assert line == "wbopt: error: tasks.ee.frame='no_such_frame': robot 'jaco' has no such frame"
    # what the Hydra app is given: the options first, as its plain argparse reads them
    parser, args = parse_args([*flag, "experiment=mine"])
    handed_on = parser.parse_args(canonical_argv(parser, args, [*flag, "experiment=mine"]))
    if spelling != END_TO_END:
        assert handed_on.config_dir == str(user) and handed_on.overrides == ["experiment=mine"]
        return
    assert handed_on.config_dir is None and handed_on.overrides == [flag[0], "experiment=mine"]
    (user / "experiment" / "mine.yaml").write_text(USER_EXPERIMENT.format(frame="j2s6s200_end_effector"))
    code, _, err = run(*flag, "experiment=mine", NO_VIDEO)
    assert code == 0, err[-2000:]
    assert json.loads((tmp_path / "runs/mine/uf-cca-seed1/status.json").read_text())["status"] == "done"


def test_a_start_that_does_not_exist_is_one_line(run, tmp_path):
    """The start group is optional, so Hydra would drop a misspelt one silently."""
    line = one_error_line(*run("experiment=g06", "start=lwr_table_ufx"))
    assert line == "wbopt: error: start='lwr_table_ufx': no such config (available: lwr_table_uf)"
    # found while job #1 is composed, before it is handed on: named as job #1, not as the job before
    line = one_error_line(*run("-m", "experiment=lwr_table", "controller=uf", "start=lwr_table_uf,nope"))
    assert line == ("wbopt: error: job #1 (experiment=lwr_table controller=uf start=nope): "
                    "start='nope': no such config (available: lwr_table_uf)")
    assert not (tmp_path / "runs").exists()
    user = tmp_path / "mine"
    (user / "start").mkdir(parents=True)
    (user / "start" / "g06_uf.yaml").write_text("# @package optimizer\nx0: [14.0, 0.5]\n")
    code, _, err = run("-cd", str(user), "experiment=g06", "budget=2")  # read as g06's start
    assert code == 0, err[-2000:]
    saved = yaml.safe_load((tmp_path / "runs/g06/cca-seed1,budget=2/config.yaml").read_text())
    assert saved["optimizer"]["x0"] == [14.0, 0.5]


def test_a_missing_config_dir_is_one_line(run, tmp_path):
    line = one_error_line(*run("--config-dir", str(tmp_path / "nope"), "experiment=g06"))
    assert line.startswith("wbopt: error: --config-dir=") and line.endswith("no such directory")


def test_the_panda_example_runs_yaml_only_from_its_own_folder(run, tmp_path):
    code, _, err = run("--config-dir", str(PANDA), "experiment=panda_wall", "budget=3", "sim.duration=0.5", NO_VIDEO)
    assert code == 0, err[-2000:]
    run_dir = tmp_path / "runs/panda_wall/uf-cca-seed1,budget=3,sim.duration=0.5"
    best = json.loads((run_dir / "best.json").read_text())
    assert best["feasible"] and len(best["parameters"]) == 15  # 3 tasks × 5 RBFs
    # joint, torque limits, 6 wall points, the 11 links' clearance the build adds, diverged
    assert len(best["constraints"]) == 7 * 2 + 7 * 2 + 6 + 11 + 1


EXTENSION = {
    "hold_joint.py": '''
        """A new task type: hold one joint at a goal angle (A = e_jᵀ, b = PD)."""
        import numpy as np
        from wbopt.tasks.base import Task

        class HoldJoint(Task):
            def __init__(self, robot, name, joint: int, goal_deg: float, kp: float, kd=None):
                super().__init__(name, kp, kd)
                self.joint, self.goal = int(joint), np.radians(goal_deg)
                self.row = np.zeros((1, robot.nv))
                self.row[0, self.joint] = 1.0

            def jacobian(self, robot, q):
                return self.row

            def reference(self, robot, q, v, t):
                return np.array([self.kp * (self.goal - q[self.joint]) - self.kd * v[self.joint]])
        ''',
    "weighted_sum.py": '''
        """A new controller: tau = nle + M sum_i alpha_i pinv(A_i) b_i."""
        import numpy as np
        from wbopt.controllers.base import Controller

        class WeightedSum(Controller):
            @property
            def priority_names(self):
                return self.task_names

            def _torque(self, q, v, t, alpha, A, b, rows):
                acc = sum(a * np.linalg.pinv(A[r0:r1]) @ b[r0:r1] for a, r0, r1 in zip(alpha, rows[:-1], rows[1:]))
                return self.robot.data.M @ acc + self.robot.data.nle
        ''',
    "coordinate_search.py": '''
        """A new optimizer: one coordinate at a time, keeps the best feasible point."""
        import numpy as np
        from wbopt.optim.base import Optimizer

        class CoordinateSearch(Optimizer):
            def __init__(self, dimension, x0, bounds, seed, budget, step: float = 0.2):
                super().__init__(dimension, x0, step, bounds, seed, budget)
                self.x, self.k = self.x0.copy(), 0

            def ask(self):
                x = self.x.copy()
                x[self.k % self.n] += self.sigma0 * self.width[self.k % self.n] * self.rng.choice([-1.0, 1.0])
                return np.clip(x, self.lower, self.upper)[None]

            def _tell(self, X, costs, G):
                self.k += 1
                if self.result.feasible:
                    self.x = self.result.x.copy()
        ''',
}

EXTENSION_YAML = {
    "controller/weighted_sum.yaml": "_target_: myext.weighted_sum.WeightedSum\n",
    "optimizer/coordinate_search.yaml": textwrap.dedent("""\
        name: coordinate_search
        x0: lower
        make:
          _target_: myext.coordinate_search.CoordinateSearch
          _partial_: true
          step: 0.3
        """),
    "experiment/ext.yaml": textwrap.dedent("""\
        # @package _global_
        defaults:
          - jaco_wall
          - override /controller: weighted_sum
          - override /optimizer: coordinate_search
        experiment_name: ext
        budget: 4
        baseline: null   # the Jaco's hand-tuned profile has 15 values, this experiment 20
        optimizer:
          x0: lower
        sim:
          duration: 0.3
        tasks:
          wrist:
            _target_: myext.hold_joint.HoldJoint
            joint: 5
            goal_deg: 10.0
            kp: 5.0
        """),
}


def test_a_task_a_controller_and_an_optimizer_from_outside_wbopt(run, tmp_path, monkeypatch):
    package = tmp_path / "src" / "myext"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("")
    for name, code in EXTENSION.items():
        (package / name).write_text(textwrap.dedent(code))
    user = tmp_path / "conf"
    for name, text in EXTENSION_YAML.items():
        (user / name).parent.mkdir(parents=True, exist_ok=True)
        (user / name).write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path / "src"))  # the user's PYTHONPATH
    monkeypatch.delenv("WBOPT_TARGETS", raising=False)
    try:
        refused = one_error_line(*run("--config-dir", str(user), "experiment=ext", NO_VIDEO))
        assert refused.startswith("wbopt: error: ") and "_target_='myext." in refused and "not an allowed target" in refused
        assert not any(name.startswith("myext") for name in sys.modules)  # refused before anything was imported
        monkeypatch.setenv("WBOPT_TARGETS", "myext.*")  # the user allows their own package, outside any config
        code, _, err = run("--config-dir", str(user), "experiment=ext", NO_VIDEO)
    finally:
        for name in [n for n in sys.modules if n == "myext" or n.startswith("myext.")]:
            del sys.modules[name]
    assert code == 0, err[-3000:]
    run_dir = tmp_path / "runs/ext/weighted_sum-coordinate_search-seed1"
    df = pd.read_parquet(run_dir / "evaluations.parquet")
    assert len(df) == 4 and set(df["controller"]) == {"weighted_sum"} and set(df["method"]) == {"coordinate_search"}
    best = json.loads((run_dir / "best.json").read_text())
    assert best["parameter_names"][-5:] == [f"wrist_w{k}" for k in range(5)]  # the 4th task got its priorities


FAILING_OPTIMIZER = '''
import numpy as np
from wbopt.optim.base import Optimizer

class FailsOnSeed2(Optimizer):
    def __init__(self, dimension, x0, bounds, seed, budget):
        super().__init__(dimension, x0, 0.1, bounds, seed, budget)

    def ask(self):
        if self.seed == 2:
            raise RuntimeError("broken on purpose")
        return self.x0[None]

    def _tell(self, X, costs, G):
        pass
'''


def test_a_sweep_with_a_failed_job_exits_nonzero_naming_it(tmp_path):
    """The real process: exit status 1 when a job of the sweep failed."""
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "failing.py").write_text(FAILING_OPTIMIZER)
    (tmp_path / "conf" / "optimizer").mkdir(parents=True)
    (tmp_path / "conf" / "optimizer" / "failing.yaml").write_text(
        "name: failing\nx0: lower\nmake:\n  _target_: failing.FailsOnSeed2\n  _partial_: true\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "src"), "WBOPT_TARGETS": "failing.FailsOnSeed2"}
    out = wbopt("-m", "-cd", str(tmp_path / "conf"), "experiment=g06", "optimizer=failing", "budget=2", "seed=1,2,3",
                cwd=tmp_path, env=env)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == (
        f"wbopt: error: 1 of 3 jobs failed: #1 {tmp_path / 'runs/g06/failing-seed2,budget=2'}")
    status = json.loads((tmp_path / "runs/g06/failing-seed2,budget=2/status.json").read_text())
    assert status["error"] == "RuntimeError: broken on purpose"


def test_the_task_returns_the_best_feasible_fitness_to_optuna(run, tmp_path):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    code, out, err = run("-m", "experiment=g06", "budget=3", "hydra/sweeper=optuna", "hydra.sweeper.n_trials=2",
                         "hydra.sweeper.direction=maximize", "hydra.sweeper.sampler.seed=1",
                         "optimizer.make.sigma0=interval(0.05,0.5)")
    assert code == 0, err[-2000:]
    bests = [json.loads(p.read_text())["fitness"] for p in tmp_path.rglob("best.json")]
    assert len(bests) == 2
    reported = next(line for line in (out + err).splitlines() if "Best value:" in line)
    assert float(reported.split("Best value:")[1]) == pytest.approx(max(bests))


def test_a_wrong_key_in_a_users_yaml_is_named_in_one_line(run, tmp_path):
    (tmp_path / "experiment").mkdir()
    (tmp_path / "experiment" / "mine.yaml").write_text(
        USER_EXPERIMENT.format(frame="j2s6s200_end_effector") + "    gain: 3.0\n")
    line = one_error_line(*run("-cd", str(tmp_path), "experiment=mine"))
    assert line.startswith("wbopt: error: tasks.ee.gain=3.0: unknown key (allowed: frame, goal, kd, kp")
