"""The side tools (wbopt.report, wbopt.run.replay, wbopt.run.sample, the analysis loader) on run
folders with a broken file: each names the folder and the file in one line, skips that folder,
goes on with the others and writes nothing outside the folder it was given.

The good folders are real runs, as cheap as they come: three analytic g06 runs of 2 evaluations
(report, analysis) and one jaco_wall run of 2 evaluations, 0.3 s, no video (replay), made once
per module and copied per test."""

import html
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))

TINY_RENDER = ["--fps", "5", "--width", "16", "--height", "16", "--frames", "2"]

# Five levels of ten aliases: over 10⁵ nodes from 200 bytes, past config_size's bound.
ALIAS_BOMB = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
    f"{n}: &{n} [{', '.join(['*' + p] * 10)}]\n" for p, n in zip("abcd", "bcde"))


def yaml_problem(text: str) -> str:
    """What the YAML parser in use (libyaml's where PyYAML has it, else PyYAML's own: their words
    differ) says is wrong with text."""
    from wbopt.run import config_size

    try:
        yaml.compose(text, Loader=config_size._LOADER)
    except yaml.MarkedYAMLError as exc:
        return exc.problem
    raise AssertionError(f"{text!r} parses")


def set_seed_to_a_word(path: Path):
    from omegaconf import OmegaConf

    cfg = OmegaConf.load(path)
    cfg.seed = "one"
    OmegaConf.save(cfg, path)


# kind: (what is done to the run folder: (file, its new content, None: removed, or a function of its
# path), the file the tools name, the problem they name (None: nothing to name), the tools that read it)
BROKEN = {
    "status_garbage": ([("status.json", "not json {")], "status.json",
                       "not valid JSON (Expecting value at line 1, column 1)", {"report", "analysis"}),
    "status_list": ([("status.json", '["done"]')], "status.json", "not a JSON object (a list)", {"report", "analysis"}),
    "status_missing": ([("status.json", None)], "status.json", "missing", {"report", "analysis"}),
    "best_garbage": ([("best.json", '{"fitness": 1')], "best.json",
                     "not valid JSON (Expecting ',' delimiter at line 1, column 14)", {"report", "analysis", "replay"}),
    "best_shape": ([("best.json", '{"fitness": "high", "feasible": true}')], "best.json",
                   "'fitness'='high': expected a number", {"report", "analysis", "replay"}),
    "best_constraints": ([("best.json", '{"fitness": -0.5, "feasible": true, "constraints": "none"}')], "best.json",
                         "'constraints'='none': expected a mapping of numbers", {"report", "analysis", "replay"}),
    "best_missing": ([("best.json", None)], "best.json", "missing", {"report", "analysis", "replay"}),
    "evaluations_garbage": ([("evaluations.parquet", b"PAR1 not a table")], "evaluations.parquet",
                            "not a Parquet table (Parquet magic bytes not found in footer)", {"report", "analysis"}),
    "evaluations_shape": ([("evaluations.parquet", "columns")], "evaluations.parquet",
                          "no column 'run_id', 'experiment', 'method', 'seed', 'eval', 'fitness', 'feasible', "
                          "'best_fitness'", {"report", "analysis"}),
    "evaluations_missing": ([("evaluations.parquet", None), ("evaluations.csv", None)], "evaluations.parquet",
                            "missing", {"report", "analysis"}),
    "evaluations_csv_garbage": ([("evaluations.csv", '"a,b\n')], "evaluations.csv", None, set()),  # Parquet read
    "evaluations_only_csv": ([("evaluations.parquet", None)], "evaluations.csv", None, set()),  # the copy read
    "evaluations_only_csv_garbage": ([("evaluations.parquet", None), ("evaluations.csv", b"\x00\xff")],
                                     "evaluations.csv", "not a CSV table ('utf-8' codec can't decode byte 0xff in "
                                     "position 1: invalid start byte)", {"report", "analysis"}),
    "config_garbage": ([("config.yaml", "budget: [1, 2\n")], "config.yaml",
                       f"not valid YAML ({yaml_problem('budget: [1, 2')} at line 2, column 1)", {"analysis", "replay"}),
    "config_alias_bomb": ([("config.yaml", ALIAS_BOMB)], "config.yaml",
                          "expands to more than 100000 nodes (aliases counted where used)", {"analysis", "replay"}),
    "config_binary": ([("config.yaml", b"\xff\xfe")], "config.yaml", "cannot be read (UnicodeDecodeError)",
                      {"analysis", "replay"}),
    "config_missing": ([("config.yaml", None)], "config.yaml", "missing", {"analysis", "replay"}),
    "config_seed_word": ([("config.yaml", set_seed_to_a_word)], "config.yaml", "seed='one': expected an integer",
                         {"analysis", "replay"}),
}
# replay reads more of these files than the others, and says more about them: (other content or
# None, its problem)
REPLAY_PROBLEM = {
    "best_shape": ('{"fitness": -0.1, "feasible": true, "parameters": [1.0, 2.0]}',
                   "'parameters' holds 2 values; the experiment has 15"),
    "config_seed_word": (None, "seed='one': must be an integer in [0, 4294967295]"),
}


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """Real run folders, made in this process (no interpreter to start per run)."""
    from tests.conftest import compose_config
    from wbopt.run.runner import run_job

    base = tmp_path_factory.mktemp("made")
    for seed in (1, 2, 3):
        cfg = compose_config(["experiment=g06", "optimizer=cca", f"seed={seed}", "budget=2"])
        assert run_job(cfg, base / "g06" / f"seed{seed}") == "done"
    cfg = compose_config(["experiment=jaco_wall", "budget=2", "sim.duration=0.3", "video=false"])
    assert run_job(cfg, base / "jaco", controller="uf") == "done"
    return base


def snapshot(root: Path, leave_out: Path | None = None) -> dict:
    """Every path below root (but below leave_out) with its bytes; folders as None."""
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() else None) for p in sorted(root.rglob("*"))
            if leave_out is None or not p.is_relative_to(leave_out)}


def break_file(folder: Path, name: str, content) -> None:
    path = folder / name
    if content is None:
        path.unlink()
    elif callable(content):
        content(path)
    elif content == "columns":  # a good Parquet table, not the evaluations one
        pd.DataFrame({"x": [1.0]}).to_parquet(path)
    else:
        path.write_bytes(content if isinstance(content, bytes) else content.encode())


def break_folder(folder: Path, kind: str) -> None:
    for name, content in BROKEN[kind][0]:
        break_file(folder, name, content)


@pytest.fixture
def sweep(made, tmp_path):
    """(DIR, its run folders sorted, the first broken by the caller) with a sibling folder beside DIR."""
    root = tmp_path / "sweep"
    shutil.copytree(made / "g06", root)
    folders = sorted(p.parent for p in root.rglob("status.json"))
    shutil.copytree(folders[1], tmp_path / "sibling")  # outside DIR: must not change
    return root, folders


@pytest.fixture
def robot(made, tmp_path):
    root = tmp_path / "robot"
    for name in ("a", "b"):
        shutil.copytree(made / "jaco", root / name)
    shutil.copytree(made / "jaco", tmp_path / "sibling")
    return root, [root / "a", root / "b"]


def tool_main(tool):
    if tool == "report":
        from wbopt.report import main
    elif tool == "replay":
        from wbopt.run.replay import main
    else:
        from study_382 import main
    return main


@pytest.mark.parametrize("kind", list(BROKEN))
@pytest.mark.parametrize("tool", ["report", "analysis"])
def test_a_broken_file_is_one_line_and_the_others_are_reported(sweep, tool, kind, tmp_path, capsys):
    root, folders = sweep
    _, name, problem, readers = BROKEN[kind]
    broken, good = folders[0], folders[1:]
    break_folder(broken, kind)
    outside, inside_broken = snapshot(tmp_path, leave_out=root), snapshot(broken)
    rc = tool_main(tool)([str(root)])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    assert rc == 0
    assert snapshot(tmp_path, leave_out=root) == outside and snapshot(broken) == inside_broken
    prefix = "report" if tool == "report" else "study_382"
    read = tool in readers
    assert err.splitlines() == ([f"{prefix}: {broken / name}: {problem}"] if read else [])
    if tool == "report":
        page = (root / "report.html").read_text()
        seeds = sorted(int(s) for s in pd.Series(page.split('">seed ')[1:]).str.extract(r"^(\d+)")[0])
        rel = broken.relative_to(root)
        if read:
            assert f"<li>skipped: {html.escape(f'{rel}/{name}: {problem}')}</li>" in page
            assert f"{len(good)} finished runs of {len(good)} (1 folder(s) skipped, listed below)" in page
            assert seeds == [2, 3]  # the two good runs' links; seed 1 is the broken one
        else:
            assert "skipped" not in page and seeds == [1, 2, 3]
        assert pd.read_csv(root / "summary.csv")["runs"].tolist() == [len(good) + (not read)]
    else:
        summary = pd.read_csv(root / "study_382.csv")
        assert summary["runs"].tolist() == [len(good) + (not read)]


ANALYSIS = ["compare", "icub_safety", "lwr_table", "reach_figs", "reach_table", "standup_table", "study_381",
            "study_382", "surrogate_table"]


@pytest.mark.parametrize("script", ANALYSIS)
def test_every_analysis_script_names_a_broken_folder_and_goes_on(made, script, tmp_path, capsys):
    """Each script that reads run folders, on a sweep of an analytic and a robot experiment with one
    broken best.json: one line for it, then whatever the script makes of the rest (a table, or one
    line that nothing it knows is there), never a traceback."""
    import importlib

    root = tmp_path / "mixed"
    shutil.copytree(made / "g06", root / "g06")
    shutil.copytree(made / "jaco", root / "jaco")
    (root / "g06" / "seed1" / "best.json").write_text("{")
    outside = snapshot(tmp_path, leave_out=root)
    rc = importlib.import_module(script).main([str(root), "--out", str(root / "out")])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err and rc in (0, 1)
    lines = err.splitlines()
    assert lines[0] == (f"{script}: {root / 'g06' / 'seed1' / 'best.json'}: not valid JSON "
                        "(Expecting property name enclosed in double quotes at line 1, column 2)")
    assert len(lines) == 1 + (rc == 1), lines  # and, where the script has nothing left to show, a line saying so
    assert snapshot(tmp_path, leave_out=root) == outside


def test_an_analysis_out_that_takes_no_file_is_one_line_before_reading(sweep, tmp_path, capsys, monkeypatch):
    import tempfile

    from study_382 import main

    import wbopt.report

    root, _ = sweep
    (tmp_path / "afile").write_text("a file\n")
    monkeypatch.setattr(wbopt.report, "read_run_file", lambda *a: pytest.fail("read before checking --out"))
    for out, why in ((tmp_path / "afile", "File exists"), (tmp_path / "afile" / "deeper", "Not a directory")):
        assert exit_status(main, [str(root), "--out", str(out)]) == 2
        assert capsys.readouterr().err == f"study_382: error: --out='{out}': cannot write in it ({why})\n"

    def refuse(*a, **k):  # a read-only folder, as root sees none (root writes through mode bits)
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    assert exit_status(main, [str(root), "--out", str(tmp_path / "ro")]) == 2
    assert capsys.readouterr().err == (f"study_382: error: --out='{tmp_path / 'ro'}': "
                                       "cannot write in it (Permission denied)\n")
    assert exit_status(main, [str(tmp_path / "nowhere")]) == 2
    assert capsys.readouterr().err == f"study_382: error: DIR='{tmp_path / 'nowhere'}': not a folder\n"


def test_every_folder_broken_is_exit_2_after_naming_each(sweep, tmp_path, capsys):
    from study_382 import main as study

    from wbopt.report import main as report

    root, folders = sweep
    for f in folders:
        (f / "best.json").unlink()
    outside = snapshot(tmp_path, leave_out=root)
    assert report([str(root)]) == 2
    assert capsys.readouterr().err.splitlines() == [f"report: {f / 'best.json'}: missing" for f in folders] + [
        f"report: error: no finished runs below {root}"]
    assert study([str(root)]) == 1
    assert capsys.readouterr().err.splitlines() == [f"study_382: {f / 'best.json'}: missing" for f in folders] + [
        f"study_382: no finished analytic runs below {root}"]
    assert not (root / "report.html").exists() and snapshot(tmp_path, leave_out=root) == outside


def test_an_image_linked_from_outside_the_sweep_is_not_embedded(sweep, tmp_path, capsys):
    from wbopt.report import main

    root, folders = sweep
    secret = tmp_path / "secret.png"
    secret.write_bytes(b"not for the page")
    for f in folders:
        (f / "best_rollout.png").symlink_to(secret)
    assert main([str(root)]) == 0
    page = (root / "report.html").read_text()
    assert "priorities, distance, torques" not in page and page.count("<figcaption>convergence</figcaption>") == 1


@pytest.mark.parametrize("kind", list(BROKEN))
def test_replay_skips_a_broken_folder_and_draws_the_others(robot, kind, tmp_path, capsys):
    from wbopt.run.replay import main

    root, (broken, good) = robot
    _, name, problem, readers = BROKEN[kind]
    content, problem = REPLAY_PROBLEM.get(kind, (None, problem))
    if content is None:
        break_folder(broken, kind)
    else:
        break_file(broken, name, content)
    outside, inside_broken = snapshot(tmp_path, leave_out=root), snapshot(broken)
    rc = main([str(root), *TINY_RENDER])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err and rc == 0
    read = "replay" in readers
    assert err.splitlines() == ([f"replay: {broken / name}: {problem}"] if read else [])
    assert (good / "best.mp4").stat().st_size > 0 and (good / "best_filmstrip.png").is_file()
    assert (broken / "best.mp4").exists() == (not read)
    if read:
        assert snapshot(broken) == inside_broken
    assert snapshot(tmp_path, leave_out=root) == outside


def test_replay_validates_a_config_before_building_from_it(robot, tmp_path, capsys, monkeypatch):
    import wbopt.run.build
    from wbopt.run.replay import main

    built = []
    real = wbopt.run.build.build_experiment
    monkeypatch.setattr(wbopt.run.build, "build_experiment", lambda cfg: built.append(cfg) or real(cfg))
    root, (broken, good) = robot
    from omegaconf import OmegaConf

    for folder, key, value in ((broken, "robot._target_", "os.system"), (good, "sim", 5)):
        cfg = OmegaConf.load(folder / "config.yaml")
        OmegaConf.update(cfg, key, value, merge=False)
        OmegaConf.save(cfg, folder / "config.yaml")
    outside = snapshot(tmp_path, leave_out=root)
    assert main([str(root), *TINY_RENDER]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and not built  # neither config reached the builder
    assert err[0].startswith(f"replay: {broken / 'config.yaml'}: robot._target_='os.system': not an allowed target")
    assert err[1] == f"replay: {good / 'config.yaml'}: sim=5: expected a mapping"
    assert not (good / "best.mp4").exists() and snapshot(tmp_path, leave_out=root) == outside


@pytest.mark.parametrize("args,message", [
    (["--fps", "0"], "--fps=0.0: must be a finite number > 0 (frames per second)"),
    (["--fps", "inf"], "--fps=inf: must be a finite number > 0 (frames per second)"),
    (["--fps", "nan"], "--fps=nan: must be a finite number > 0 (frames per second)"),
    (["--width", "8"], "--width=8: must be between 16 and 4096 pixels"),
    (["--height", "5000"], "--height=5000: must be between 16 and 4096 pixels"),
    (["--frames", "0"], "--frames=0: must be >= 1"),
    (["--azimuth", "nan"], "--azimuth=nan: must be a finite angle (deg)"),
    (["--width", "wide"], "argument --width: invalid int value: 'wide'"),
])
def test_replay_options_are_checked_before_anything_is_built(robot, args, message, capsys, monkeypatch):
    import wbopt.run.build
    from wbopt.run.replay import main

    monkeypatch.setattr(wbopt.run.build, "build_experiment", lambda cfg: pytest.fail("built before checking"))
    root, _ = robot
    before = snapshot(root)
    assert exit_status(main, [str(root), *args]) == 2
    assert capsys.readouterr().err == f"replay: error: {message}\n"
    assert snapshot(root) == before


def exit_status(main, argv) -> int:
    """main(argv)'s exit status, whether it returns it or argparse exits with it."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


OVERRIDES = ["experiment=lwr_table", "sim.duration=0.1"]  # never simulated: every check comes first


@pytest.mark.parametrize("args,message", [
    (["--seed", "-1"], "--seed=-1: must be an integer in [0, 4294967295]"),
    (["--seed", "4294967296"], "--seed=4294967296: must be an integer in [0, 4294967295]"),
    (["--samples", "10000001"], "--samples=10000001: must be at most 10000000"),
    (["--tolerance", "nan"], "--tolerance=nan: must be a distance >= 0 (m)"),
    (["--seed", "one"], "argument --seed: invalid int value: 'one'"),
    (["--out", "{tmp}"], "--out='{tmp}': is a folder; expected a file name"),
    (["--out", "{tmp}/afile/s.csv"], "--out='{tmp}/afile/s.csv': {tmp}/afile is not a folder"),
    (["--out", "{tmp}/afile/deeper/s.csv"], "--out='{tmp}/afile/deeper/s.csv': {tmp}/afile is not a folder"),
    (["--out", "/dev/null"], "--out='/dev/null': exists and is not a regular file"),
])
def test_sample_checks_every_option_before_simulating(tmp_path, args, message, capsys, monkeypatch):
    import wbopt.run.sample as sample

    monkeypatch.setattr(sample, "build_experiment", lambda cfg: pytest.fail("built before checking"))
    (tmp_path / "afile").write_text("a file\n")
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    before = snapshot(tmp_path)
    out = [] if "--out" in args else ["--out", str(tmp_path / "s.csv")]
    assert exit_status(sample.main, ["--samples", "1", *out, *args, *OVERRIDES]) == 2
    assert capsys.readouterr().err == f"sample: error: {message.replace('{tmp}', str(tmp_path))}\n"
    assert snapshot(tmp_path) == before


def test_sample_an_override_of_the_wrong_kind_is_one_line(tmp_path, capsys, monkeypatch):
    import wbopt.run.sample as sample

    monkeypatch.setattr(sample, "build_experiment", lambda cfg: pytest.fail("built before validating"))
    assert sample.main(["--out", str(tmp_path / "s.csv"), *OVERRIDES, "sim=5"]) == 2
    assert capsys.readouterr().err == "sample: error: sim=5: expected a mapping\n"
    assert list(tmp_path.iterdir()) == []


def test_sample_refuses_a_folder_that_takes_no_file_before_simulating(tmp_path, capsys, monkeypatch):
    import tempfile

    import wbopt.run.sample as sample

    def refuse(*a, **k):  # a read-only folder, as root sees none (root writes through mode bits)
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(sample, "build_experiment", lambda cfg: pytest.fail("built before checking"))
    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    assert sample.main(["--out", str(tmp_path / "ro" / "s.csv"), *OVERRIDES]) == 2
    assert capsys.readouterr().err == (f"sample: error: --out='{tmp_path / 'ro' / 's.csv'}': "
                                       f"cannot write in {tmp_path} (Permission denied)\n")
    assert list(tmp_path.iterdir()) == []


def test_report_refuses_an_out_it_cannot_write_before_reading(sweep, tmp_path, capsys):
    from wbopt.report import main

    root, _ = sweep
    (tmp_path / "afile").write_text("a file\n")
    before = snapshot(tmp_path)
    assert main([str(root), "--out", str(tmp_path / "afile" / "r.html")]) == 2
    assert main([str(root), "--out", str(root)]) == 2
    assert main([str(tmp_path / "nowhere")]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"report: error: --out='{tmp_path / 'afile' / 'r.html'}': {tmp_path / 'afile'} is not a folder",
        f"report: error: --out='{root}': is a folder; expected a file name",
        f"report: error: DIR='{tmp_path / 'nowhere'}': not a folder"]
    assert snapshot(tmp_path) == before


# The real exit path, one command per tool.

def command(*args, cwd=None):
    res = subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=300, cwd=cwd)
    assert "Traceback" not in res.stdout + res.stderr, res.stderr[-2000:]
    return res


def test_report_command_with_a_missing_best_json(sweep, tmp_path):
    root, folders = sweep
    (folders[2] / "best.json").unlink()
    outside = snapshot(tmp_path, leave_out=root)
    res = command("-m", "wbopt.report", str(root))
    assert res.returncode == 0 and res.stderr.splitlines() == [f"report: {folders[2] / 'best.json'}: missing"]
    assert "'runs': 2" in res.stdout and "'skipped': 1" in res.stdout
    assert snapshot(tmp_path, leave_out=root) == outside


def test_analysis_command_with_a_garbage_status_json(sweep, tmp_path):
    root, folders = sweep
    (folders[0] / "status.json").write_text("{")
    outside = snapshot(tmp_path, leave_out=root)
    res = command(str(ROOT / "analysis" / "study_382.py"), str(root))
    assert res.returncode == 0 and res.stderr.splitlines() == [
        f"study_382: {folders[0] / 'status.json'}: not valid JSON "
        "(Expecting property name enclosed in double quotes at line 1, column 2)"]
    assert pd.read_csv(root / "study_382.csv")["runs"].tolist() == [2]
    assert snapshot(tmp_path, leave_out=root) == outside


def test_replay_command_with_a_garbage_best_json(robot, tmp_path):
    root, (broken, good) = robot
    (broken / "best.json").write_text("[1, 2")
    outside = snapshot(tmp_path, leave_out=root)
    res = command("-m", "wbopt.run.replay", str(root), *TINY_RENDER)
    assert res.returncode == 0 and res.stderr.splitlines() == [
        f"replay: {broken / 'best.json'}: not valid JSON (Expecting ',' delimiter at line 1, column 6)"]
    assert (good / "best.mp4").is_file() and not (broken / "best.mp4").exists()
    assert snapshot(tmp_path, leave_out=root) == outside


def test_sample_command_with_a_negative_seed(tmp_path):
    res = command("-m", "wbopt.run.sample", "--seed", "-1", "--out", "s.csv", *OVERRIDES, cwd=tmp_path)
    assert res.returncode == 2 and res.stderr == "sample: error: --seed=-1: must be an integer in [0, 4294967295]\n"
    assert list(tmp_path.iterdir()) == []
