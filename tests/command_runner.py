"""Run shell-like commands of the docs one after another in this one Python process.

Each command is `wbopt ARGS`, `python -m MODULE ARGS` or `python SCRIPT ARGS`; it runs as its own
`__main__` (runpy, as the interpreter would run it) with its own `sys.argv`, in the current folder,
so that the imports are paid once per page instead of once per command. Reads a JSON list of argv
lists on stdin; prints one JSON object per command: its argv, exit status and output tail. Stops
at the first command that fails.
"""

import contextlib
import io
import json
import runpy
import sys


def entry(argv: list[str]) -> tuple[str, str, list[str]]:
    """(kind, target, argv as the program sees it) for a command."""
    if argv[0] == "wbopt":
        return "module", "wbopt.run.app", ["wbopt", *argv[1:]]
    if argv[0] in ("python", sys.executable) and argv[1] == "-m":
        return "module", argv[2], [argv[2], *argv[3:]]
    if argv[0] in ("python", sys.executable):
        return "path", argv[1], argv[1:]
    raise ValueError(f"not a wbopt or python command: {argv}")


def run(argv: list[str]) -> tuple[int, str]:
    kind, target, program_argv = entry(argv)
    out = io.StringIO()
    sys.argv = program_argv
    code = 0
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            if kind == "module":
                runpy.run_module(target, run_name="__main__", alter_sys=True)
            else:
                runpy.run_path(target, run_name="__main__")
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
            if stop.code is not None and not isinstance(stop.code, int):
                print(stop.code)
    return code, out.getvalue()


def main() -> int:
    for argv in json.load(sys.stdin):
        code, output = run(argv)
        print(json.dumps({"argv": argv, "code": code, "output": output[-4000:]}), flush=True)
        if code != 0:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
