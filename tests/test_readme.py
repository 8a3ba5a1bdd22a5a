"""Every shell command of the README runs, in order, in a scratch folder, with tiny budgets.

The commands are read from the README's ```bash blocks (continuation lines joined, comments
dropped); only the first two (install + default run, the tests) are left to CI itself. Each
`wbopt` command keeps its experiments, optimizers, controllers and sweep folders but gets a
budget of 4 rollouts of 0.2 s, at most 2 seeds per range or list and 2 optuna trials, the COCO runner one instance in
dimension 2 at budget 2·n, so the analysis commands after them read real (small) run folders.
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TINY = ["budget=4", "sim.duration=0.2"]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = re.sub(r"\s+#.*$", "", line.strip())
            if line and not line.startswith("#"):
                commands.append(line)
    return commands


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
        elif args[0].startswith("analysis/"):
            args = [str(ROOT / args[0]), *args[1:]]
        return [sys.executable, *args]
    raise AssertionError(f"README command of an unknown kind: {' '.join(argv)}")


def test_readme_starts_with_install_and_tests():
    commands = readme_commands()
    assert commands[0] == 'python3.11 -m venv .venv && .venv/bin/pip install -e ".[test]" && .venv/bin/wbopt'
    assert commands[1] == ".venv/bin/python -m pytest -q"
    with open(ROOT / ".ci" / "run") as ci:
        assert ".venv/bin/python -m pytest -q" in ci.read()


@pytest.mark.slow
def test_every_readme_command_runs(tmp_path):
    (tmp_path / "examples").symlink_to(ROOT / "examples")  # README paths are relative to the checkout
    for command in readme_commands()[2:]:
        argv = tiny(shlex.split(command))
        out = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=900)
        assert out.returncode == 0, f"{command}\n{out.stdout[-1500:]}\n{out.stderr[-3000:]}"
