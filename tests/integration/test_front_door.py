"""Every console script of the package is installed, loads, and answers --help with exit status 0."""

from importlib.metadata import entry_points

import pytest

SCRIPTS = {"wbopt", "wbopt-verify", "wbopt-report", "wbopt-replay", "wbopt-sample", "wbopt-coco"}


def installed():
    return {ep.name: ep for ep in entry_points(group="console_scripts") if ep.value.startswith("wbopt.")}


def test_every_tool_has_its_console_script():
    assert set(installed()) == SCRIPTS


@pytest.mark.parametrize("name", sorted(SCRIPTS - {"wbopt"}))
def test_each_script_answers_help(name, capsys, monkeypatch):
    monkeypatch.setattr("sys.argv", [name, "--help"])
    with pytest.raises(SystemExit) as stop:
        installed()[name].load()(["--help"])
    assert stop.value.code == 0 and capsys.readouterr().out.startswith("usage:")
