"""verify catches every tamper of a run folder that docs/verify.md says it checks: status.json,
config.yaml, both copies of the evaluations table and best.json are checked against each other,
every column the runner derives is recomputed from the rows, best.json must be the best the rows
imply, and a best that does not re-simulate (robots) or re-evaluate (analytic problems) to what it
claims, or any file written from that re-simulation that holds other values (best.json's, the
constraints, the trajectory, limits and scene tables, baseline.json, earlier stages' bests), is
reported: one line naming the folder and the file (and its column or key), exit 1. Folders it
cannot verify are named (exit 3); a config.yaml too large or expanding too far, and options that
would make the checks vacuous, are refused in one line (exit 2)."""

import json
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from wbopt.run.build import build_experiment
from wbopt.run.config_size import MAX_FILE_BYTES, MAX_NODES, MAX_SEQUENCE
from wbopt.run.runner import config_digest, run_job
from wbopt.run.verify import MAX_JSON_BYTES, main as verify_main

from tests.conftest import compose_config

RUNS = {  # folder below the fixture's root: overrides (each a few evaluations)
    "jaco_wall/seed1": ["experiment=jaco_wall", "budget=6", "sim.duration=0.2", "seed=1", "video=false"],
    "jaco_wall/seed2": ["experiment=jaco_wall", "budget=6", "sim.duration=0.2", "seed=2", "video=false"],
    "g06/seed1": ["experiment=g06", "budget=30", "seed=1"],
    "g06/seed2": ["experiment=g06", "budget=30", "seed=2"],
    "g06/infeasible": ["experiment=g06", "budget=4", "optimizer.x0=lower"],  # no feasible row: least violating
    # the bootstrap (stage 0) finds nothing feasible in 15 evaluations; cca (stage 1) reports
    "g06/staged": ["experiment=g06", "optimizer=bootstrap_cca", "budget=30", "optimizer.x0=lower"],
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("runs")
    with pytest.MonkeyPatch.context() as mp:
        for plot in ("convergence_plot", "rollout_plot"):  # verify reads no figure
            mp.setattr(f"wbopt.run.plots.{plot}", lambda *a, **k: None)
        for name, overrides in RUNS.items():
            controller = "uf" if name.startswith("jaco") else None
            assert run_job(compose_config(overrides), root / name, controller=controller) == "done"
    return root


def copy(runs: Path, dest: Path, *names) -> Path:
    for name in names:
        shutil.copytree(runs / name, dest / "runs" / name)
    return dest / "runs"


def edit_json(path: Path, change) -> None:
    record = json.loads(path.read_text())
    change(record)
    path.write_text(json.dumps(record))


def table(d: Path) -> pd.DataFrame:
    return pd.read_parquet(d / "evaluations.parquet")


def edit_table(d: Path, change, copies=("parquet", "csv")) -> None:
    """Both copies edited alike, as a careful forger would (the runner writes them from one table)."""
    t = change(table(d))
    if "parquet" in copies:
        t.to_parquet(d / "evaluations.parquet", index=False)
    if "csv" in copies:
        t.to_csv(d / "evaluations.csv", index=False)


def set_cell(column, row, value):
    def change(t):
        t[column] = t[column].astype(object) if isinstance(value, str) else t[column]
        t.loc[row, column] = value
        return t
    return change


def best(d: Path) -> dict:
    return json.loads((d / "best.json").read_text())


def status(d: Path) -> dict:
    return json.loads((d / "status.json").read_text())


def column_line(column, row, got, want, why, bad, n, name="evaluations.parquet") -> str:
    return f"{name}: {column} of row {row} is {got}, the rows imply {want} ({why}); {bad} of {n} rows disagree"


def best_row(t: pd.DataFrame) -> int:
    """1-based row of the first feasible evaluation of the highest fitness (the optimizers' result)."""
    return int(t["fitness"].where(t["feasible"]).idxmax()) + 1


def replace_best(d: Path, row: int) -> None:
    """best.json given the fitness (and feasibility, violation) of another logged row."""
    r = table(d).iloc[row - 1]
    edit_json(d / "best.json", lambda b: b.update(fitness=float(r["fitness"]), feasible=bool(r["feasible"]),
                                                 max_violation=float(r["max_violation"])))


def hand_tuned_as_best(d: Path) -> list[str]:
    """best.json replaced by baseline.json (a worse logged evaluation: the start), run_id kept."""
    b, t = best(d), table(d)
    base = json.loads((d / "baseline.json").read_text())
    assert base["fitness"] in t["fitness"].tolist() and base["fitness"] < b["fitness"]  # logged, and worse
    (d / "best.json").write_text(json.dumps({**base, "run_id": b["run_id"]}))
    i = best_row(t)
    return [f"best.json's fitness {base['fitness']:.6g} (feasible) is not the best the rows imply: row {i}, "
            f"fitness {t['fitness'].iloc[i - 1]:.6g}, the best feasible"]


def analytic_parameters_shifted(d: Path) -> list[str]:
    old = best(d)
    edit_json(d / "best.json", lambda b: b.update(parameters=[p + 0.5 for p in b["parameters"]]))
    b = best(d)
    rec = build_experiment(OmegaConf.load(d / "config.yaml")).problem.record(np.array(b["parameters"]))
    ev = rec.evaluation
    violated = ";".join(f"g{j + 1}" for j, g in enumerate(ev.g) if g > 1e-9)
    assert violated and ev.fitness != b["fitness"]
    # best.json's other values, as re-evaluated: every constraint, the distance to x*, f, max_violation
    changed = [k for k in ("g1", "g2") if ev.g[int(k[1]) - 1] != old["constraints"][k]]
    assert changed == ["g1", "g2"]
    n = len(changed) + 4  # distance_to_x_star, f, final_error_m, max_violation
    return [f"reported feasible but violates {violated}; fitness differs by {abs(ev.fitness - b['fitness']):.3g} "
            f"(re-simulated: {ev.fitness:.6g})",
            f"best.json: constraints.g1 is {old['constraints']['g1']:.10g}, re-simulated {ev.g[0]:.10g}; {n} values differ"]


def last_best_fitness_zero(d: Path) -> list[str]:
    t = table(d)
    n, true = len(t), t["best_fitness"].iloc[-1]
    edit_table(d, set_cell("best_fitness", n - 1, 0.0))
    return [column_line("best_fitness", n, 0, f"{true:.10g}", "the running best of the feasible fitness", 1, n)]


def worse_feasible_as_best(d: Path) -> list[str]:
    t = table(d)
    i = best_row(t)
    worse = int(np.flatnonzero(t["feasible"] & (t["fitness"] < t["fitness"].iloc[i - 1]))[0]) + 1
    replace_best(d, worse)
    return [f"best.json's fitness {t['fitness'].iloc[worse - 1]:.6g} (feasible) is not the best the rows imply: "
            f"row {i}, fitness {t['fitness'].iloc[i - 1]:.6g}, the best feasible"]


def more_violating_as_best(d: Path, which="the rows") -> list[str]:
    t = table(d)
    rows = t[t["stage"] == t["stage"].max()]
    least = int(rows["max_violation"].idxmin()) + 1
    other = int(rows["max_violation"].idxmax()) + 1
    replace_best(d, other)
    return [f"best.json's fitness {t['fitness'].iloc[other - 1]:.6g} (infeasible) is not the best {which} imply: "
            f"row {least}, fitness {t['fitness'].iloc[least - 1]:.6g}, the least violating "
            f"(max_violation {t['max_violation'].iloc[least - 1]:.6g})"]


def earlier_stage_as_best(d: Path) -> list[str]:
    t = table(d)
    last = t["stage"].max()
    only_earlier = t[(t["stage"] < last) & ~t["fitness"].isin(t.loc[t["stage"] == last, "fitness"])]
    row = int(only_earlier.index[0]) + 1
    replace_best(d, row)
    return [f"no logged evaluation of stage {last} has best.json's fitness {t['fitness'].iloc[row - 1]:.6g}"]


def feasible_flipped(d: Path) -> list[str]:
    t = table(d)
    row = int(np.flatnonzero(~t["feasible"])[0])
    edit_table(d, set_cell("feasible", row, True))
    return [column_line("feasible", row + 1, "True", "False", "feasible ⇔ max_violation = 0 and φ finite", 1, len(t))]


def negative_violation(d: Path) -> list[str]:
    t = table(d)
    row = int(np.flatnonzero(t["feasible"])[0])
    edit_table(d, set_cell("max_violation", row, -1.0))
    return [column_line("max_violation", row + 1, -1, 0, "max_violation = max(0, max_j g_j)", 1, len(t)),
            column_line("feasible", row + 1, "True", "False", "feasible ⇔ max_violation = 0 and φ finite", 1, len(t))]


def cost_edited(d: Path) -> list[str]:
    t = table(d)
    edit_table(d, set_cell("cost", 1, 0.5))
    return [column_line("cost", 2, 0.5, f"{-t['fitness'].iloc[1]:.10g}", "cost = −fitness", 1, len(t))]


def fitness_nan(d: Path) -> list[str]:
    t = table(d)
    row = int(np.flatnonzero(~t["feasible"])[0])
    edit_table(d, lambda t: t.assign(fitness=t["fitness"].where(t.index != row), cost=t["cost"].where(t.index != row)))
    return [column_line("fitness", row + 1, "nan", "-inf", "φ is never NaN", 1, len(t))]


def renumbered(d: Path) -> list[str]:
    n = len(table(d))
    edit_table(d, lambda t: t.assign(eval=t["eval"] + 1))
    return [column_line("eval", 1, 2, 1, "evaluations are numbered 1..n", n, n)]


def ident_changed(column, value, want, why):
    def edit(d: Path) -> list[str]:
        n = len(table(d))
        edit_table(d, lambda t: t.assign(**{column: value}))
        return [column_line(column, 1, repr(value) if isinstance(value, str) else value, want, why, n, n)]
    return edit


def controller_renamed(d: Path) -> list[str]:
    t = table(d)
    n, run = len(t), t["run_id"].iloc[0].rsplit("-", 1)[0]
    edit_table(d, lambda t: t.assign(controller="ghc"))
    return [column_line("run_id's name", 1, repr(run), repr(run.replace("-uf-", "-ghc-")),
                        "experiment-controller-method-seed of config.yaml and the controller column", n, n)]


def one_controller_changed(d: Path) -> list[str]:
    n = len(table(d))
    edit_table(d, set_cell("controller", 2, "ghc"))
    return [column_line("controller", 3, "'ghc'", "'uf'", "the run's controller, row 1's", 1, n)]


def analytic_controller(d: Path) -> list[str]:
    n = len(table(d))
    edit_table(d, lambda t: t.assign(controller="uf"))
    return [column_line("controller", 1, "'uf'", "''", "an analytic problem has no controller", n, n)]


def csv_cell(d: Path) -> list[str]:
    t = table(d)
    edit_table(d, set_cell("fitness", 1, 0.25), copies=("csv",))
    return [f"evaluations.csv: fitness of row 2 is '0.25', evaluations.parquet's {t['fitness'].iloc[1]:.10g}; "
            f"1 of {len(t)} rows differ"]


def csv_column_dropped(d: Path) -> list[str]:
    t = table(d)
    edit_table(d, lambda t: t.drop(columns=["reason"]), copies=("csv",))
    return [f"evaluations.csv holds {len(t)} rows of {len(t.columns) - 1} columns, evaluations.parquet {len(t)} rows "
            f"of {len(t.columns)} (or the columns differ)"]


def truncated(d: Path) -> list[str]:
    run = status(d)["run_id"]
    edit_table(d, lambda t: t.iloc[:3])
    return [f"evaluations.parquet holds 3 rows of ['{run}'], status.json says 6 of {run}"]


def evaluations_of(other_name):
    def edit(d: Path) -> list[str]:
        other = d.parent / other_name
        for f in ("evaluations.parquet", "evaluations.csv"):
            shutil.copy(other / f, d / f)
        n, run, mine = len(table(d)), status(other)["run_id"], status(d)
        fitness = best(d)["fitness"]
        assert fitness not in table(d)["fitness"].tolist()  # this seed's best is not among the other's rows
        return [f"evaluations.parquet holds {n} rows of ['{run}'], status.json says {mine['evaluations']} of "
                f"{mine['run_id']}", column_line("seed", 1, 1, 2, "config.yaml's seed", n, n),
                column_line("run_id's name", 1, "'jaco_wall-uf-cca-seed1'", "'jaco_wall-uf-cca-seed2'",
                            "experiment-controller-method-seed of config.yaml and the controller column", n, n),
                f"no feasible logged evaluation has best.json's fitness {fitness:.6g}"]
    return edit


def best_of(other_name):
    def edit(d: Path) -> list[str]:
        shutil.copy(d.parent / other_name / "best.json", d / "best.json")
        fitness = best(d)["fitness"]
        assert fitness not in table(d)["fitness"].tolist()  # the other seed's best is not logged here
        return [f"best.json names run {best(d)['run_id']}, status.json {status(d)['run_id']}",
                f"no feasible logged evaluation has best.json's fitness {fitness:.6g}"]
    return edit


def fitness_changed(d: Path) -> list[str]:
    edit_json(d / "best.json", lambda b: b.update(fitness=b["fitness"] + 0.01))
    return [f"no feasible logged evaluation has best.json's fitness {best(d)['fitness']:.6g}"]


def status_run_changed(d: Path) -> list[str]:
    old = status(d)["run_id"]
    edit_json(d / "status.json", lambda s: s.update(run_id="someone-else"))
    return [f"evaluations.parquet holds {len(table(d))} rows of ['{old}'], status.json says {len(table(d))} of "
            f"someone-else", f"best.json names run {old}, status.json someone-else"]


def value_line(name, key, got, want, n=1) -> str:
    return f"{name}: {key} is {got}, re-simulated {want}; {n} values differ"


def json_value(name, key, value, shown):
    """name's `key` (a.b for nested) set to value; the line naming it, with the true value re-simulated."""
    def edit(d: Path) -> list[str]:
        record = json.loads((d / name).read_text())
        *path, last = key.split(".")
        inner = record
        for k in path:
            inner = inner[k]
        true = inner.get(last, "missing")
        if value is None:
            del inner[last]
        else:
            inner[last] = value
        (d / name).write_text(json.dumps(record))
        want = "missing" if true == "missing" else f"{true:.10g}" if isinstance(true, float) else repr(true)
        return [value_line(name, key, shown, want)]
    return edit


def table_cell(name, column, row):
    """One cell of a table the runner writes from the re-simulation, nudged."""
    def edit(d: Path) -> list[str]:
        path = d / name
        t = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
        true = t[column].iloc[row]
        t.loc[row, column] = true + 0.125
        t.to_parquet(path, index=False) if path.suffix == ".parquet" else t.to_csv(path, index=False)
        shown = f"{true + 0.125:.10g}" if path.suffix == ".parquet" else repr(repr(float(true + 0.125)))
        return [f"{name}: {column} of row {row + 1} is {shown}, re-simulated {true:.10g}; 1 of {t.size} values differ"]
    return edit


def baseline_moved(d: Path) -> list[str]:
    """baseline.json's parameters are config.yaml's hand-tuned profile (its values re-evaluated from it)."""
    base = json.loads((d / "baseline.json").read_text())
    edit_json(d / "baseline.json", lambda b: b.update(parameters=[p + 1.0 for p in b["parameters"]]))
    n = len(base["parameters"])
    return [value_line("baseline.json", "parameters[0]", f"{base['parameters'][0] + 1.0:.10g}",
                       f"{base['parameters'][0]:.10g}", n)]


def stage_relabelled(d: Path) -> list[str]:
    t = table(d)
    row = int(np.flatnonzero(t["stage"] == 1)[2])
    edit_table(d, set_cell("stage", row, 0))
    return ["evaluations.parquet: stage of row {} is 0 after 1 (a staged method runs its 2 stages in order, "
            "from 0)".format(row + 1)]


def stages_merged(d: Path) -> list[str]:
    edit_table(d, lambda t: t.assign(stage=0))
    return ["best_stage0.json is there, but the rows end in stage 0"]


def stage_ends_early(d: Path) -> list[str]:
    t = table(d)
    n = int((t["stage"] == 0).sum())
    edit_table(d, lambda t: t.iloc[:n])
    edit_json(d / "status.json", lambda s: s.update(evaluations=n))
    assert best(d)["fitness"] not in table(d)["fitness"].tolist()  # the best is stage 1's
    return [f"evaluations.parquet: the rows end in stage 0 of 2 after {n} of 30 evaluations "
            "(a staged method leaves a stage early only for the next)",
            f"no logged evaluation has best.json's fitness {best(d)['fitness']:.6g}"]


def best_edit(change, line):
    def edit(d: Path) -> list[str]:
        b = best(d)
        edit_json(d / "best.json", change)
        return [line.format(**b)]
    return edit


def write(name, text):
    def edit(d: Path) -> None:
        (d / name).write_text(text) if isinstance(text, str) else (d / name).write_bytes(text)
    return edit


def then(edit, *lines):
    """The edit, then exactly these lines expected."""
    def both(d: Path) -> list[str]:
        edit(d)
        return list(lines)
    return both


def unlink(name):
    return lambda d: (d / name).unlink()


DIGEST = "config.yaml is not the config the run recorded in status.json (digest differs)"
NON_FINITE = "best.json holds non-finite parameters or a NaN fitness"

# name: (folder forged, the untouched folder beside it, forgery → every stderr line about the folder, in order;
#        a compiled pattern matches a line whose numbers come from a re-simulation)
TAMPERS = {
    # best.json
    "best fitness changed": ("jaco_wall/seed2", "jaco_wall/seed1", fitness_changed),
    "best fitness NaN": ("jaco_wall/seed2", "jaco_wall/seed1",
                         best_edit(lambda b: b.update(fitness=float("nan")), NON_FINITE)),
    "best parameters changed": ("jaco_wall/seed2", "jaco_wall/seed1", lambda d: (edit_json(
        d / "best.json", lambda b: b.update(parameters=[p + 1.0 for p in b["parameters"]])), [re.compile(
            r"(reported feasible but violates \S+; )?fitness differs by \S+ \(re-simulated: \S+\)"),
            re.compile(r"best\.json: \S+ is \S+, re-simulated \S+; \d+ values differ")])[1]),
    "best parameters garbage": ("jaco_wall/seed2", "jaco_wall/seed1",
                                best_edit(lambda b: b.update(parameters=["x"]), NON_FINITE)),
    "best parameters one short": ("jaco_wall/seed2", "jaco_wall/seed1", best_edit(
        lambda b: b.update(parameters=b["parameters"][:-1]), "best.json holds 14 parameters, the problem has 15")),
    "best feasible not a boolean": ("jaco_wall/seed2", "jaco_wall/seed1", best_edit(
        lambda b: b.update(feasible="yes"), "best.json's feasible is 'yes', not true or false")),
    "best of another run": ("jaco_wall/seed2", "jaco_wall/seed1", best_of("seed1")),
    "best deleted": ("jaco_wall/seed2", "jaco_wall/seed1", then(unlink("best.json"), "best.json is missing")),
    "best garbage": ("jaco_wall/seed2", "jaco_wall/seed1", then(write("best.json", "{not json"), "best.json is not JSON")),
    "best too large": ("g06/seed2", "g06/seed1", then(write("best.json", " " * (MAX_JSON_BYTES + 1)),
                                                     f"best.json is larger than {MAX_JSON_BYTES} bytes")),
    "best a list": ("jaco_wall/seed2", "jaco_wall/seed1", then(
        write("best.json", "[1, 2]"), "best.json is not a JSON object with parameters, fitness and feasible")),
    "best fitness invented": ("jaco_wall/seed2", "jaco_wall/seed1", best_edit(
        lambda b: b.update(feasible=True, fitness=-0.5), "no feasible logged evaluation has best.json's fitness -0.5")),
    "best is the hand-tuned evaluation": ("jaco_wall/seed2", "jaco_wall/seed1", hand_tuned_as_best),
    "best is a worse feasible row": ("g06/seed2", "g06/seed1", worse_feasible_as_best),
    "best is a more violating row": ("g06/infeasible", "g06/seed1", more_violating_as_best),
    "best is a more violating row of the last stage": ("g06/staged", "g06/seed1",
                                                       lambda d: more_violating_as_best(d, "the rows of stage 1")),
    "best is from an earlier stage": ("g06/staged", "g06/seed1", earlier_stage_as_best),
    "analytic best parameters shifted": ("g06/seed2", "g06/seed1", analytic_parameters_shifted),
    # what the runner writes from the re-simulated best: every value, every table
    "best max_violation changed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "max_violation", 0.5, "0.5")),
    "best constraint changed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value(
        "best.json", "constraints.j2s6s200_joint_1_qmax", -99.0, "-99")),
    "best final error changed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "final_error_m", 0.001, "0.001")),
    "best status changed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "status", "diverged", "'diverged'")),
    "best fitness floor changed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "fitness_floor", 0.0, "0")),
    "best value added": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "note", "checked", "'checked'")),
    "best value removed": ("jaco_wall/seed2", "jaco_wall/seed1", json_value("best.json", "final_error_m", None, "missing")),
    "analytic f_star changed": ("g06/seed2", "g06/seed1", json_value("best.json", "f_star", -7000.0, "-7000")),
    "analytic distance to x* changed": ("g06/seed2", "g06/seed1", json_value("best.json", "distance_to_x_star", 0.0, "0")),
    "constraints.csv edited": ("jaco_wall/seed2", "jaco_wall/seed1", table_cell("constraints.csv", "value", 3)),
    "constraints.csv deleted": ("g06/seed2", "g06/seed1", then(unlink("constraints.csv"), "constraints.csv is missing")),
    "trajectory parquet edited": ("jaco_wall/seed2", "jaco_wall/seed1",
                                  table_cell("best_trajectory.parquet", "q_j2s6s200_joint_2_deg", 5)),
    "trajectory csv edited": ("jaco_wall/seed2", "jaco_wall/seed1", table_cell("best_trajectory.csv", "hand_x_m", 7)),
    "trajectory garbage": ("jaco_wall/seed2", "jaco_wall/seed1", then(write("best_trajectory.parquet", b"PAR1 junk"),
                                                                    "best_trajectory.parquet is not a parquet table")),
    "limits edited": ("jaco_wall/seed2", "jaco_wall/seed1", table_cell("limits.csv", "effort_nm", 0)),
    "scene edited": ("jaco_wall/seed2", "jaco_wall/seed1", table_cell("scene.csv", "center_x_m", 0)),
    "scene deleted": ("jaco_wall/seed2", "jaco_wall/seed1", then(unlink("scene.csv"), "scene.csv is missing")),
    "baseline fitness changed": ("jaco_wall/seed2", "jaco_wall/seed1", lambda d: json_value(
        "baseline.json", "fitness", -0.01, "-0.01")(d)),
    "baseline parameters changed": ("jaco_wall/seed2", "jaco_wall/seed1", baseline_moved),
    "baseline deleted": ("jaco_wall/seed2", "jaco_wall/seed1", then(unlink("baseline.json"), "baseline.json is missing")),
    "baseline in a run without one": ("g06/seed2", "g06/seed1", then(
        write("baseline.json", '{"parameters": [14, 1], "fitness": 0, "feasible": true}'),
        "baseline.json is there, but config.yaml has no hand-tuned profile (baseline)")),
    "earlier stage's best changed": ("g06/staged", "g06/seed1", json_value("best_stage0.json", "max_violation", 0.0, "0")),
    "earlier stage's best deleted": ("g06/staged", "g06/seed1", then(unlink("best_stage0.json"), "best_stage0.json is missing")),
    "earlier stage's constraints edited": ("g06/staged", "g06/seed1", table_cell("constraints_stage0.csv", "value", 1)),
    "a stage file in a run of one stage": ("g06/seed2", "g06/seed1", then(
        lambda d: (d / "best_stage0.json").write_text((d / "best.json").read_text()),
        "best_stage0.json is there, but the rows end in stage 0")),
    "a row relabelled to an earlier stage": ("g06/staged", "g06/seed1", stage_relabelled),
    "every row relabelled to stage 0": ("g06/staged", "g06/seed1", stages_merged),
    "the rows cut at the end of stage 0": ("g06/staged", "g06/seed1", stage_ends_early),
    # config.yaml and status.json
    "config value changed": ("jaco_wall/seed2", "jaco_wall/seed1", then(lambda d: (d / "config.yaml").write_text(
        (d / "config.yaml").read_text().replace("duration: 0.2", "duration: 0.3")), DIGEST)),
    "status digest changed": ("jaco_wall/seed2", "jaco_wall/seed1", then(
        lambda d: edit_json(d / "status.json", lambda s: s.update(config_digest="0" * 10)), DIGEST)),
    "status count changed": ("g06/seed2", "g06/seed1", lambda d: (edit_json(
        d / "status.json", lambda s: s.update(evaluations=99)),
        [f"evaluations.parquet holds 30 rows of ['{status(d)['run_id']}'], status.json says 99 of {status(d)['run_id']}"])[1]),
    "status run changed": ("g06/seed2", "g06/seed1", status_run_changed),
    # the evaluations table: files
    "evaluations deleted": ("jaco_wall/seed2", "jaco_wall/seed1", then(unlink("evaluations.parquet"),
                                                                     "evaluations.parquet is missing")),
    "evaluations garbage": ("jaco_wall/seed2", "jaco_wall/seed1", then(
        write("evaluations.parquet", b"PAR1 garbage"), "evaluations.parquet is unreadable (not a parquet table)")),
    "evaluations of another run": ("jaco_wall/seed2", "jaco_wall/seed1", evaluations_of("seed1")),
    "evaluations truncated": ("jaco_wall/seed2", "jaco_wall/seed1", truncated),
    "csv deleted": ("g06/seed2", "g06/seed1", then(unlink("evaluations.csv"), "evaluations.csv is missing")),
    "csv garbage": ("g06/seed2", "g06/seed1", then(write("evaluations.csv", b"\xff\xfe\x00garbage"),
                                                  "evaluations.csv is not a CSV table")),
    "csv cell edited": ("g06/seed2", "g06/seed1", csv_cell),
    "csv column dropped": ("g06/seed2", "g06/seed1", csv_column_dropped),
    # the evaluations table: every derived column
    "last best_fitness 0 (robot)": ("jaco_wall/seed2", "jaco_wall/seed1", last_best_fitness_zero),
    "last best_fitness 0 (analytic)": ("g06/seed2", "g06/seed1", last_best_fitness_zero),
    "an infeasible row made feasible": ("g06/seed2", "g06/seed1", lambda d: feasible_flipped(d)[:1]),
    "a negative max_violation": ("g06/seed2", "g06/seed1", negative_violation),
    "cost edited": ("g06/seed2", "g06/seed1", cost_edited),
    "fitness NaN": ("g06/seed2", "g06/seed1", fitness_nan),
    "evaluations renumbered": ("g06/seed2", "g06/seed1", renumbered),
    "experiment renamed": ("g06/seed2", "g06/seed1", ident_changed("experiment", "g07", "'g06'",
                                                                   "config.yaml's experiment_name")),
    "method renamed": ("g06/seed2", "g06/seed1", ident_changed("method", "slsqp", "'cca'", "config.yaml's optimizer.name")),
    "seed changed": ("g06/seed2", "g06/seed1", ident_changed("seed", 7, 2, "config.yaml's seed")),
    "controller renamed": ("jaco_wall/seed2", "jaco_wall/seed1", controller_renamed),
    "one row's controller changed": ("jaco_wall/seed2", "jaco_wall/seed1", one_controller_changed),
    "an analytic run given a controller": ("g06/seed2", "g06/seed1", analytic_controller),
    "a column dropped": ("g06/seed2", "g06/seed1", then(lambda d: edit_table(d, lambda t: t.drop(columns=["best_fitness"])),
                                                       "evaluations.parquet lacks the column(s) best_fitness")),
    "a column of text": ("g06/seed2", "g06/seed1", then(
        lambda d: edit_table(d, lambda t: t.assign(fitness=t["fitness"].map(str))),
        "evaluations.parquet: column(s) fitness of the wrong type (numbers, integers, true/false expected)")),
    "no rows": ("g06/seed2", "g06/seed1", then(lambda d: edit_table(d, lambda t: t.iloc[:0]),
                                               "evaluations.parquet holds no rows")),
}


def test_untouched_folders_of_every_kind_verify(runs, tmp_path, capsys):
    root = copy(runs, tmp_path, *RUNS)
    assert verify_main([str(root)]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert (f"verify: 6 runs re-simulated, 2 bests violate a constraint, 0 feasible bests collide (full link geometry), "
            f"0 disagree with their best.json, 0 run folders disagree with themselves, 0 run folders not verified; "
            f"table in {root / 'verify.csv'}") in out
    v = pd.read_csv(root / "verify.csv")
    assert sorted(Path(f).relative_to(root).as_posix() for f in v["folder"]) == sorted(RUNS)
    assert (v["fitness_diff"] == 0).all()  # analytic runs re-evaluated too


# The tampers that read the untouched folder beside theirs (the other seed's files)
READS_THE_OTHER = {"evaluations of another run", "best of another run"}


@pytest.fixture(scope="module")
def tampered(runs, tmp_path_factory):
    """Every tamper applied to its own copy of its folder, beside untouched copies of the
    folders they were forged from, all verified by one verify (the folders are verified one by
    one, nothing of one reaches another): its exit status, each folder's lines (the prefix
    "verify: FOLDER: " removed), the lines naming no folder, and each tamper's folder and expected lines."""
    import contextlib
    import io

    root = tmp_path_factory.mktemp("tampered") / "runs"
    cases = {}
    for i, (tamper, (name, other_name, edit)) in enumerate(TAMPERS.items()):
        case = root / f"case{i:02d}"
        shutil.copytree(runs / name, case / name)
        if tamper in READS_THE_OTHER:
            shutil.copytree(runs / other_name, case / other_name)
        cases[tamper] = (case / name, edit(case / name))
    untouched = [root / "untouched" / other for other in sorted({o for _, o, _ in TAMPERS.values()})]
    for folder in untouched:
        shutil.copytree(runs / folder.relative_to(root / "untouched"), folder)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = verify_main([str(root)])
    folders = [f for f, _ in cases.values()] + untouched + [root / f"case{i:02d}" / TAMPERS[t][1]
                                                             for i, t in enumerate(TAMPERS) if t in READS_THE_OTHER]
    said, stray = {f: [] for f in folders}, []
    for line in err.getvalue().splitlines():
        owner = [f for f in folders if line.startswith(f"verify: {f}: ")]
        (said[owner[0]] if owner else stray).append(line.removeprefix(f"verify: {owner[0]}: ") if owner else line)
    return code, said, stray, cases, untouched


def test_tampered_folders_fail_verify_and_the_untouched_ones_beside_them_verify(tampered):
    code, said, stray, cases, untouched = tampered
    assert code == 1 and stray == []  # every line names its folder; nothing refused (exit 2)
    others = untouched + [f for f in said if f not in {c for c, _ in cases.values()} and f not in untouched]
    assert len(others) == len(untouched) + len(READS_THE_OTHER)
    assert all(said[f] == [] for f in others), {f: said[f] for f in others if said[f]}


@pytest.mark.parametrize("tamper", list(TAMPERS))
def test_every_tamper_is_reported(tampered, tamper):
    _, said, _, cases, _ = tampered
    folder, expected = cases[tamper]
    got = said[folder]
    assert len(got) == len(expected), got
    for line, want in zip(got, expected):
        assert want.fullmatch(line) if isinstance(want, re.Pattern) else line == want, (line, want)


NOT_VERIFIED = {
    "running": (lambda d: edit_json(d / "status.json", lambda s: s.update(status="running")),
                "status.json says 'running': the run has not finished (or was killed; rerun it to resume)"),
    "failed": (lambda d: edit_json(d / "status.json", lambda s: s.update(status="failed", error="boom")),
               "status.json says 'failed': the run ended in an error (status.json holds it)"),
    "unknown status": (lambda d: edit_json(d / "status.json", lambda s: s.update(status="great")),
                       "status.json says 'great', not a status wbopt writes"),
    "status garbage": (write("status.json", "{garbage"), "status.json is not JSON"),
    "status a list": (write("status.json", '["done"]'), "status.json is not a JSON object"),
    "status missing": (unlink("status.json"), "status.json is missing"),
    "status too large": (write("status.json", " " * (MAX_JSON_BYTES + 1)), f"status.json is larger than {MAX_JSON_BYTES} bytes"),
}


@pytest.mark.parametrize("case", list(NOT_VERIFIED))
def test_a_folder_that_cannot_be_verified_is_named_and_counted(runs, tmp_path, capsys, case):
    root = copy(runs, tmp_path, "g06/seed1", "g06/seed2")
    edit, why = NOT_VERIFIED[case]
    edit(root / "g06/seed2")
    assert verify_main([str(root)]) == 3
    out, err = capsys.readouterr()
    assert err.splitlines() == [f"verify: {root / 'g06/seed2'}: not verified: {why}"]
    assert "verify: 1 runs re-simulated" in out and "0 run folders disagree with themselves, 1 run folders not verified" in out


def test_a_forgery_outranks_a_folder_not_verified_and_hydra_folders_are_no_runs(runs, tmp_path, capsys):
    root = copy(runs, tmp_path, "g06/seed1", "g06/seed2")
    hydra = root / "g06/seed1/.hydra"  # what Hydra writes into a job's folder
    hydra.mkdir()
    for f in ("config.yaml", "hydra.yaml", "overrides.yaml"):
        (hydra / f).write_text("a: 1\n")
    edit_json(root / "g06/seed1/status.json", lambda s: s.update(status="running"))
    expected = last_best_fitness_zero(root / "g06/seed2")
    assert verify_main([str(root)]) == 1
    assert capsys.readouterr().err.splitlines() == [
        f"verify: {root / 'g06/seed1'}: not verified: status.json says 'running': the run has not finished "
        "(or was killed; rerun it to resume)", f"verify: {root / 'g06/seed2'}: {expected[0]}"]


def test_only_unfinished_folders_exit_3_and_only_foreign_files_2(runs, tmp_path, capsys):
    root = copy(runs, tmp_path, "g06/seed1")
    (root / "g06/seed1/evaluations.parquet").rename(root / "g06/seed1/evaluations.bak")
    edit_json(root / "g06/seed1/status.json", lambda s: s.update(status="failed"))
    assert verify_main([str(root)]) == 3
    assert capsys.readouterr() == ("", f"verify: {root / 'g06/seed1'}: not verified: status.json says 'failed': the run "
                                       "ended in an error (status.json holds it)\n")
    empty = tmp_path / "empty"
    (empty / "notes").mkdir(parents=True)
    (empty / "notes/readme.txt").write_text("no run here\n")
    assert verify_main([str(empty)]) == 2
    assert capsys.readouterr().err == f"verify: no run folders below {empty}\n"


def alias_bomb(levels: int = 9, fan: int = 9) -> str:
    """A few hundred bytes of YAML whose aliases stand for fan**levels nodes."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * fan)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("text,why", [
    (": : [\n", re.compile(r"not valid YAML \(.+\)")), ("- 1\n- 2\n", "not a YAML mapping"), (None, "missing"),
    (alias_bomb(), f"expands to more than {MAX_NODES} nodes (aliases counted where used)"),
    ("q: [" + ", ".join(["0"] * (2 * MAX_SEQUENCE)) + "]\n", f"a list of {2 * MAX_SEQUENCE} items (at most {MAX_SEQUENCE})"),
    ("a: &a [*a]\n", "an alias inside its own anchor (a recursive structure)"),
    ("pad: '" + "x" * MAX_FILE_BYTES + "'\n", f"larger than {MAX_FILE_BYTES} bytes"),
    (b"seed: \xff\xfe\n", "cannot be read (UnicodeDecodeError)")])
def test_a_garbage_or_oversized_config_is_refused_in_one_line(runs, tmp_path, capsys, text, why):
    """config.yaml is bounded before OmegaConf expands it (wbopt.run.config_size): a YAML bomb in a
    run folder is one line, at once, and the other run is still verified."""
    root = copy(runs, tmp_path, "g06/seed1", "g06/seed2")
    path = root / "g06/seed2/config.yaml"
    if text is None:
        path.unlink()
    else:
        path.write_text(text) if isinstance(text, str) else path.write_bytes(text)
    started = time.perf_counter()
    assert verify_main([str(root)]) == 2
    out, err = capsys.readouterr()
    assert time.perf_counter() - started < 30
    prefix = f"verify: error: {path}: "
    assert err.startswith(prefix) and err.endswith("\n") and err.count("\n") == 1, err
    reason = err[len(prefix):-1]
    assert why.fullmatch(reason) if isinstance(why, re.Pattern) else reason == why, reason
    assert (root / "verify.csv").exists() and "verify: 1 runs re-simulated" in out  # the other run is verified


@pytest.mark.parametrize("flag,value,why", [
    ("--tol", "nan", "must be a finite tolerance >= 0"), ("--tol", "inf", "must be a finite tolerance >= 0"),
    ("--tol", "-1e-9", "must be a finite tolerance >= 0"), ("--clearance", "nan", "must be a finite distance >= 0 (m)"),
    ("--clearance", "-0.01", "must be a finite distance >= 0 (m)"),
    ("--clearance", "-inf", "must be a finite distance >= 0 (m)")])
def test_a_tolerance_that_would_make_the_checks_vacuous_is_refused(runs, tmp_path, capsys, flag, value, why):
    root = copy(runs, tmp_path, "g06/seed1")
    assert verify_main([str(root), f"{flag}={value}"]) == 2
    assert capsys.readouterr().err == f"verify: error: {flag}={float(value)!r}: {why}\n"
    assert not (root / "verify.csv").exists()


def test_a_dir_that_is_not_a_folder_is_refused(tmp_path, capsys):
    assert verify_main([str(tmp_path / "nowhere")]) == 2
    assert capsys.readouterr().err == f"verify: error: DIR='{tmp_path / 'nowhere'}': not a folder\n"


def config_forged(d: Path, change) -> Path:
    """config.yaml edited, its digest recomputed (a plain hash: anyone can) and the run renamed by
    it everywhere (status.json, both tables, best.json)."""
    path = d / "config.yaml"
    cfg = OmegaConf.load(path)
    change(cfg)
    path.write_text(OmegaConf.to_yaml(cfg))
    digest = config_digest(cfg)
    run_id = status(d)["run_id"].rsplit("-", 1)[0] + f"-{digest}"
    edit_json(d / "status.json", lambda s: s.update(config_digest=digest, run_id=run_id))
    edit_json(d / "best.json", lambda b: b.update(run_id=run_id))
    edit_table(d, lambda t: t.assign(run_id=run_id))
    return path


def test_a_config_forged_with_its_digest_is_caught_by_the_re_simulation(runs, tmp_path, capsys):
    """The wall moved 1 cm: the digest agrees, but best.json's and baseline.json's wall constraints
    do not re-simulate."""
    root = copy(runs, tmp_path, "jaco_wall/seed1", "jaco_wall/seed2")
    folder = root / "jaco_wall/seed2"
    config_forged(folder, lambda cfg: cfg.scene.wall.center.__setitem__(0, 0.51))
    assert verify_main([str(root)]) == 1
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2, lines
    for line, name in zip(lines, ("best", "baseline")):
        assert re.fullmatch(rf"verify: {re.escape(str(folder))}: {name}\.json: constraints\.wall_\S+ is "
                            r"\S+, re-simulated \S+; \d+ values differ", line), line


def test_a_forged_baseline_length_is_one_line(runs, tmp_path, capsys):
    root = copy(runs, tmp_path, "jaco_wall/seed2")
    folder = root / "jaco_wall/seed2"
    config_forged(folder, lambda cfg: cfg.__setitem__("baseline", [0, 1]))
    assert verify_main([str(root)]) == 1
    assert capsys.readouterr().err == (f"verify: {folder}: baseline.json cannot be re-evaluated: config.yaml's "
                                       "baseline=[0, 1]: expected 15 values\n")


@pytest.mark.parametrize("change", [lambda cfg: cfg.__setitem__("constraints", 3),
                                    lambda cfg: cfg.__setitem__("fitness", "x")], ids=["constraints 3", "fitness text"])
def test_a_config_no_builder_expects_is_one_line(runs, tmp_path, capsys, change):
    root = copy(runs, tmp_path, "jaco_wall/seed1", "jaco_wall/seed2")
    path = config_forged(root / "jaco_wall/seed2", change)
    assert verify_main([str(root)]) == 2
    out, err = capsys.readouterr()
    assert err.startswith(f"verify: error: {path}: ") and err.count("\n") == 1 and "Traceback" not in out + err, err
    assert "verify: 1 runs re-simulated" in out
