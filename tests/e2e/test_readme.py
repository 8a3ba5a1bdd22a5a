"""Every shell command of the README and of the docs pages runs, with tiny budgets.

The commands are read from the ```bash blocks (continuation lines joined, comments dropped). The
README's first two (install + default run, the tests) are left to CI itself; its other commands
must stand, in the same order, on the page that explains them (docs/running.md), which runs them.
Each docs page runs its commands in order in one scratch folder, so that an analysis command reads
the runs made before it. Each `wbopt` command keeps its experiments, optimizers, controllers and
sweep folders but gets a budget of 4 rollouts of 0.2 s, at most 2 seeds per range or list and 2
optuna trials, the COCO runner one instance in dimension 2 at budget 2·n (cocopp without its figures), the census 2 samples,
the GHC's rest poses 5 starts.
"""

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TINY = ["budget=4", "sim.duration=0.2"]
PAGES = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").rglob("*.md"))


def bash_commands(text: str) -> list[tuple[str, str]]:
    """(`## ` section title, command) for every command of the text's ```bash blocks, in order."""
    found, title = [], "(top)"
    for m in re.finditer(r"^## ([^\n]*)$|```bash\n(.*?)```", text, re.S | re.M):
        if m.group(1) is not None:
            title = m.group(1).strip()
            continue
        for line in m.group(2).replace("\\\n", " ").splitlines():
            line = re.sub(r"\s+#.*$", "", line.strip())
            if line and not line.startswith("#"):
                found.append((title, line))
    return found


def readme_sections() -> dict[str, list[str]]:
    """`## ` section title → its commands, in README order (the top section holds the first two)."""
    sections = {}
    for title, command in bash_commands((ROOT / "README.md").read_text()):
        sections.setdefault(title, []).append(command)
    return sections


def readme_commands() -> list[str]:
    return [c for commands in readme_sections().values() for c in commands]


def page_commands(page: str) -> list[str]:
    """A docs page's commands in order, less the README's first two (which CI runs)."""
    first_two = readme_commands()[:2]
    return [c for _, c in bash_commands((ROOT / page).read_text()) if c not in first_two]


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
            if args[0].endswith("coco_table.py") and "--cocopp" in args:  # its pages, not its figures
                args.append("--cocopp-no-figures")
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


def is_subsequence(short: list[str], long: list[str]) -> bool:
    rest = iter(long)
    return all(any(c == d for d in rest) for c in short)


def test_the_readme_commands_are_run_on_their_docs_page():
    """The README shows a selection of docs/running.md's commands, in that page's order."""
    shown = [c for title, commands in readme_sections().items() if title != "(top)" for c in commands]
    assert readme_sections()["(top)"] == readme_commands()[:2] and len(shown) == 10
    assert is_subsequence(shown, page_commands("docs/running.md"))


def test_the_readme_stays_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 200


RUN_PAGES = [p for p in PAGES if page_commands(p)]


@pytest.mark.slow
@pytest.mark.parametrize("page", RUN_PAGES, ids=[p.removeprefix("docs/").removesuffix(".md") for p in RUN_PAGES])
def test_every_docs_command_runs(tmp_path, page):
    """A page's commands in order, in one scratch folder (its analysis reads its own runs), one after the other
    in one Python process (tests/command_runner.py: each runs as its own `__main__`, as `python -m` would)."""
    (tmp_path / "examples").symlink_to(ROOT / "examples")  # paths in the docs are relative to the checkout
    env, commands = dict(os.environ), []
    for command in page_commands(page):
        argv = shlex.split(command)
        if argv[0] == "export":  # set for the whole process, so it must come before the page's commands
            assert not commands, f"{page}: an export after a command: {command}"
            key, _, value = argv[1].partition("=")
            env[key] = value
        else:
            commands.append(tiny(argv))
    out = subprocess.run([sys.executable, str(ROOT / "tests" / "command_runner.py")], input=json.dumps(commands),
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=1800)
    results = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    failed = [r for r in results if r["code"] != 0]
    assert out.returncode == 0 and not failed and len(results) == len(commands), (
        f"{page}: {failed[0]['argv'] if failed else ''}\n{failed[0]['output'] if failed else ''}\n{out.stderr[-3000:]}")
