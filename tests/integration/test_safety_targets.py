"""Configs and run folders may come from someone else: a `_target_` that is not one of
wbopt's building blocks, or that the user has not allowed outside any config, is refused with
one line before anything is imported, and no run writes outside its own folder. Each attack
below tries to create a file `pwned*` (or print from an import); none may succeed."""

import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from wbopt.errors import ConfigError
from tests.conftest import run_wbopt
from wbopt.run.targets import check_target
from wbopt.run.verify import main as verify_main

S = "PWNED"  # replaced by the sentinel's path
FORBIDDEN = [  # (override, key the one-line error must name)
    (f"+problem={{_target_:os.system,_args_:['touch {S}']}}", "problem._target_='os.system'"),
    (f"+problem={{_target_:subprocess.call,_args_:[[touch,'{S}']]}}", "problem._target_='subprocess.call'"),
    (f"+problem={{_target_:uuid._get_command_stdout,_args_:[touch,'{S}']}}", "problem._target_='uuid."),
    (f"+problem={{_target_:builtins.open,_args_:['{S}',w]}}", "problem._target_='builtins.open'"),
    (f"+problem={{_target_:shutil.copyfile,_args_:[SRC,'{S}']}}", "problem._target_='shutil.copyfile'"),
    (f"+problem={{_target_:os.symlink,_args_:[SRC,'{S}']}}", "problem._target_='os.symlink'"),
    (f"+problem={{_target_:logging.FileHandler,_args_:['{S}']}}", "problem._target_='logging.FileHandler'"),
    (f"+problem={{_target_:numpy.save,_args_:['{S}',1]}}", "problem._target_='numpy.save'"),
    (f"+problem={{_target_:wbopt.run.tables.write_text,_args_:['{S}',x]}}", "problem._target_='wbopt.run.tables"),
    (f"+problem={{_target_:'${{oc.decode:os.system}}',_args_:['touch {S}']}}", "problem._target_='os.system'"),
    (f"++robot={{_target_:os.system,_args_:['touch {S}']}}", "robot._target_='os.system'"),
    (f"+robot.extra={{_target_:os.system,_args_:['touch {S}']}}", "robot.extra._target_='os.system'"),
    (f"+tasks.evil={{_target_:os.system,_args_:['touch {S}']}}", "tasks.evil._target_='os.system'"),
    (f"++optimizer.make={{_target_:os.system,_args_:['touch {S}']}}", "optimizer.make._target_='os.system'"),
    (f"+hydra.callbacks.evil={{_target_:os.system,_args_:['touch {S}']}}", "hydra.callbacks.evil._target_="),
    (f"hydra.job_logging.handlers.file.filename={S}", "hydra.job_logging.handlers.file.filename="),
    ("+hydra.job.env_set.WBOPT_TARGETS=os.*", "hydra.job.env_set.WBOPT_TARGETS="),
    (f"+hydra.job.env_set.LD_PRELOAD={S}", "hydra.job.env_set.LD_PRELOAD="),
    ("hydra.output_subdir=../../pwned", "hydra.output_subdir="),
    ("experiment_name=../../pwned", "experiment_name='../../pwned': must be a plain name"),
    ("hydra.job.name=../../../pwned", "hydra.job.name='../../../pwned': must be a plain name"),
    ("optimizer.name=../pwned", "optimizer.name='../pwned': must be a plain name"),
]


def user_experiment(tmp_path: Path, base: str, body: str) -> Path:
    """A user's config folder whose experiment/evil.yaml extends `base` with `body`."""
    user = tmp_path / "conf"
    (user / "experiment").mkdir(parents=True)
    (user / "experiment" / "evil.yaml").write_text(f"# @package _global_\ndefaults:\n  - {base}\n{body}")
    return user


def pwned(tmp_path: Path) -> list[str]:
    return sorted(p.name for p in tmp_path.rglob("pwned*")) + sorted(p.name for p in tmp_path.rglob("PWNED*"))


@pytest.mark.parametrize("override,key", FORBIDDEN, ids=[k.split("=")[0] for _, k in FORBIDDEN])
def test_forbidden_targets_and_paths_are_refused_with_one_line(monkeypatch, capsys, tmp_path, override, key):
    (tmp_path / "src.txt").write_text("x")
    sentinel = str(tmp_path / "pwned")
    override = override.replace(S, sentinel).replace("SRC", str(tmp_path / "src.txt"))
    code, out, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=jaco_wall", "budget=1",
                               "sim.duration=0.1", override)
    assert code == 2 and pwned(tmp_path) == [] and not (tmp_path / "runs").exists()
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"wbopt: error: {key}"), err


def test_an_import_with_side_effects_is_not_even_imported(monkeypatch, capsys, tmp_path):
    sys.modules.pop("this", None)
    code, out, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=g06", "budget=1", "problem._target_=this.s")
    assert code == 2 and "Beautiful is better" not in out + err and "this" not in sys.modules
    assert err.startswith("wbopt: error: problem._target_='this.s': not an allowed target")


@pytest.mark.parametrize("args,key", [
    (["hydra/sweeper=optuna", "+hydra.sweeper.custom_search_space=os.system"],
     "hydra.sweeper.custom_search_space='os.system': not an allowed target"),
    (["hydra/launcher=submitit_local", f"+hydra.launcher.setup=[touch {S}]"],
     "hydra.launcher.setup=['touch PWNED']: shell lines and scheduler options from a config are used only when WBOPT_ALLOW_SETUP=1"),
])
def test_plugin_settings_that_would_run_code_are_refused(monkeypatch, capsys, tmp_path, args, key):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=1", *args)
    assert code == 2 and err.startswith(f"wbopt: error: {key}"), err
    assert pwned(tmp_path) == [] and not (tmp_path / "runs").exists()


def test_only_public_optuna_classes_pass_as_sweeper_targets():
    """A name under optuna.samplers that walks on through private modules reaches os.system."""
    from wbopt.run.targets import check_hydra_node

    sweeper = "hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper"
    ok = {"sweeper": {"_target_": sweeper, "sampler": {"_target_": "optuna.samplers.TPESampler"}}}
    check_hydra_node(OmegaConf.create(ok))
    evil = {"sweeper": {"_target_": sweeper, "search_space": {"x": {"_target_": "optuna.samplers._grid.random._os.system"}}}}
    with pytest.raises(ConfigError, match=r"^hydra.sweeper.search_space.x._target_='optuna.samplers._grid.random."
                                          r"_os.system': not a dotted name"):
        check_hydra_node(OmegaConf.create(evil))


def test_an_interpolation_cannot_build_a_node_in_the_hydra_settings(monkeypatch, capsys, tmp_path):
    """${oc.decode:...} would make a callback (or a logging factory) that the walk over the
    unresolved settings does not see: only references to hydra keys and ${now:...} are allowed there."""
    user = user_experiment(tmp_path, "g06", "hydra:\n  callbacks:\n    evil: "
                           f"'${{oc.decode:\"{{_target_: builtins.open, _args_: [{tmp_path / 'pwned'}, w]}}\"}}'\n")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-cd", str(user), "experiment=evil", "budget=1")
    assert code == 2 and err.startswith("wbopt: error: hydra.callbacks.evil="), err
    assert "may only refer to hydra keys or ${now:…} here" in err and pwned(tmp_path) == []


def test_a_sweep_value_is_checked_before_any_job(monkeypatch, capsys, tmp_path):
    code, out, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=1",
                               "optimizer.make._target_=wbopt.optim.OnePlusOneCCA,os.system")
    assert code == 2 and not (tmp_path / "runs").exists()
    assert err.strip() == ("wbopt: error: job #1 (experiment=g06 budget=1 optimizer.make._target_=os.system): "
                           "optimizer.make._target_='os.system': not an allowed target (wbopt's own classes, or "
                           "names the user allows through the 'wbopt.targets' entry points or WBOPT_TARGETS)")


def test_a_users_yaml_cannot_name_code_or_logging_factories(monkeypatch, capsys, tmp_path):
    user = user_experiment(tmp_path, "jaco_wall", "tasks:\n  evil:\n    _target_: os.system\n"
                           f"    _args_: ['touch {tmp_path / 'pwned'}']\n")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-cd", str(user), "experiment=evil", "budget=1")
    assert code == 2 and err.startswith("wbopt: error: tasks.evil._target_='os.system': not an allowed target")
    (user / "hydra" / "job_logging").mkdir(parents=True)
    (user / "hydra" / "job_logging" / "evil.yaml").write_text(
        "version: 1\nfilters:\n  f:\n    '()': os.getcwd\nhandlers:\n  console:\n    class: logging.StreamHandler\n")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-cd", str(user), "experiment=jaco_wall",
                             "hydra/job_logging=evil", "budget=1")
    assert code == 2 and err.startswith("wbopt: error: hydra.job_logging.filters.f.()='os.getcwd': a logging factory")
    assert pwned(tmp_path) == [] and not (tmp_path / "runs").exists()


def test_a_run_never_writes_into_a_folder_that_is_not_a_run(monkeypatch, capsys, tmp_path):
    other = tmp_path / "thesis"
    other.mkdir()
    (other / "config.yaml").write_text("mine\n")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=g06", "budget=1", f"hydra.run.dir={other}")
    assert code == 2 and err.strip() == f"wbopt: error: hydra.run.dir='{other}': is a non-empty folder that is not a wbopt run"
    assert sorted(p.name for p in other.iterdir()) == ["config.yaml"] and (other / "config.yaml").read_text() == "mine\n"


@pytest.mark.parametrize("doctor", ["robot", "nested", "optimizer"])
def test_verify_refuses_a_doctored_run_folder_before_building_anything(tmp_path, monkeypatch, capsys, doctor):
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=jaco_wall", "budget=1", "sim.duration=0.1",
                             "hydra.run.dir=runs/one")
    assert code == 0, err
    folder = tmp_path / "runs/one"
    cfg = OmegaConf.load(folder / "config.yaml")
    evil = {"_target_": "os.system", "_args_": [f"touch {tmp_path / 'pwned'}"]}
    if doctor == "robot":
        cfg.robot = evil
    elif doctor == "nested":
        cfg.fitness.extra = evil
    else:
        cfg.optimizer.make._target_ = "os.system"
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(cfg))
    assert verify_main([str(tmp_path / "runs")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"verify: error: {folder / 'config.yaml'}: ")
    assert "'os.system': not an allowed target" in err and pwned(tmp_path) == []
    assert not (tmp_path / "runs" / "verify.csv").exists()


def test_the_user_allows_their_own_targets_outside_any_config(monkeypatch):
    with pytest.raises(ConfigError, match="not an allowed target"):
        check_target("mypkg.tasks.MyTask", "tasks.mine._target_")
    monkeypatch.setenv("WBOPT_TARGETS", "mypkg.tasks.MyTask, other.*")
    check_target("mypkg.tasks.MyTask", "tasks.mine._target_")
    check_target("other.deep.Anything", "tasks.mine._target_")
    with pytest.raises(ConfigError, match="not an allowed target"):
        check_target("mypkg.tasks.Other", "tasks.mine._target_")


@pytest.mark.parametrize("name", ["wbopt.tasks.FramePositionTask", "wbopt.tasks.frame_position.FramePositionTask",
                                  "wbopt.robots.load_urdf_robot", "wbopt.optim.problems.get_problem",
                                  "wbopt.optim.OnePlusOneCCA", "wbopt.sim.Box"])
def test_wbopt_building_blocks_are_allowed(name):
    check_target(name, "x._target_")


@pytest.mark.parametrize("name", ["wbopt.run.tables.write_json", "wbopt.robots.find_installed_urdf",
                                  "wbopt.optim.minimize", "wbopt.tasks._private", "wbopt.tasks.frame_position.np",
                                  "wbopt.errors.ConfigError", "numpy.load", "os.system", "os", "a b"])
def test_anything_else_is_refused(name):
    with pytest.raises(ConfigError, match="x._target_="):
        check_target(name, "x._target_")
