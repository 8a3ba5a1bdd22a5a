"""Every shell command of the README runs, in order, one scratch folder per `## ` section, with tiny budgets.

The commands are read from the README's ```bash blocks (continuation lines joined, comments
dropped); only the first two (install + default run, the tests) are left to CI itself. Each
`wbopt` command keeps its experiments, optimizers, controllers and sweep folders but gets a
budget of 4 rollouts of 0.2 s, at most 2 seeds per range or list and 2 optuna trials, the COCO runner one instance in
dimension 2 at budget 2·n, the census 2 samples, the GHC's rest poses 5 starts, so the analysis commands after them read real (small) run folders.
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TINY = ["budget=4", "sim.duration=0.2"]


def readme_sections() -> dict[str, list[str]]:
    """`## ` section title → its commands, in README order (the top section holds the first two)."""
    text = (ROOT / "README.md").read_text()
    sections, title = {"(top)": []}, "(top)"
    for m in re.finditer(r"^## ([^\n]*)$|```bash\n(.*?)```", text, re.S | re.M):
        if m.group(1) is not None:
            title = m.group(1).strip()
            continue
        for line in m.group(2).replace("\\\n", " ").splitlines():
            line = re.sub(r"\s+#.*$", "", line.strip())
            if line and not line.startswith("#"):
                sections.setdefault(title, []).append(line)
    return {t: c for t, c in sections.items() if c}


def readme_commands() -> list[str]:
    return [c for commands in readme_sections().values() for c in commands]


def tiny(argv: list[str]) -> list[str]:
    """The same command with a tiny budget (every other override kept)."""
    if argv[0] == "wbopt":
        kept = [a for a in argv[1:] if not a.startswith(("budget=", "sim.duration="))]
        kept = [re.sub(r"range\((\d+),\s*\d+\)", lambda m: f"range({m.group(1)},{int(m.group(1)) + 2})", a)
                for a in kept]
        kept = [re.sub(r"^hydra.sweeper.n_trials=\d+$", "hydra.sweeper.n_trials=2", a) for a in kept]
        kept = [re.sub(r"^seed=(\d+),(\d+)(,\d+)+$", r"seed=\1,\2", a) for a in kept]  # seed lists: the first two
        return [sys.executable, "-m", "wbopt.run.app", *kept, *TINY]
    if argv[0] == "python":
        args = argv[1:]
        if args[:2] == ["-m", "wbopt.run.coco"]:
            swap = {"--dimensions": "2", "--instances": "1", "--budget-multiplier": "2"}
            args = [swap.get(args[i - 1], a) if i else a for i, a in enumerate(args)]
        elif args[:2] == ["-m", "wbopt.run.sample"]:  # a census: 2 samples of 0.2 s
            args = [("2" if i and args[i - 1] == "--samples" else a) for i, a in enumerate(args)] + ["sim.duration=0.2"]
        elif args[0].startswith("analysis/"):
            args = [str(ROOT / args[0]), *args[1:]]
            if args[0].endswith("ghc_equilibria.py"):  # 5 starts at p* and at one goal 2 cm away
                args += ["--starts", "5", "--goals", "1"]
        return [sys.executable, *args]
    raise AssertionError(f"README command of an unknown kind: {' '.join(argv)}")


def test_readme_starts_with_install_and_tests():
    commands = readme_commands()
    assert commands[0] == 'python3.11 -m venv .venv && .venv/bin/pip install -e ".[test]" && .venv/bin/wbopt'
    assert commands[1] == ".venv/bin/python -m pytest -q -n 2"
    with open(ROOT / ".ci" / "run") as ci:
        assert ci.read().rstrip().endswith("\n" + commands[1])


SECTIONS = [t for t in readme_sections() if t != "(top)"]


def test_the_sections_hold_every_command_after_the_first_two():
    assert readme_sections()["(top)"] == readme_commands()[:2]
    assert sum(len(readme_sections()[t]) for t in SECTIONS) == len(readme_commands()) - 2


@pytest.mark.slow
@pytest.mark.parametrize("section", SECTIONS, ids=[re.sub(r"\W+", "_", t)[:40].strip("_") for t in SECTIONS])
def test_every_readme_command_runs(tmp_path, section):
    """A section's commands in order, in one scratch folder (its analysis reads its own runs)."""
    (tmp_path / "examples").symlink_to(ROOT / "examples")  # README paths are relative to the checkout
    for command in readme_sections()[section]:
        argv = tiny(shlex.split(command))
        out = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=900)
        assert out.returncode == 0, f"{command}\n{out.stdout[-1500:]}\n{out.stderr[-3000:]}"
