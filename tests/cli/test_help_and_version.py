"""``--help`` keeps the units written in brackets; ``--version`` prints the package version."""

from __future__ import annotations

import re

import pytest

from isodesign import __version__
from isodesign.cli.app import main


@pytest.mark.parametrize(
    ("command", "units"),
    [
        ("analyse", ["'q1,...,qn' [rad]", "'x,y,z' [m]", "over [v; w]", "at the tool [kg]"]),
        ("run", ["--out", "--force"]),
    ],
)
def test_help_shows_the_units_in_brackets(capsys, monkeypatch, command, units):
    monkeypatch.setenv("COLUMNS", "200")  # one line per option, so the phrases stay whole
    assert main([command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for unit in units:
        assert unit in text, unit


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"isodesign {__version__}\n"
    assert re.fullmatch(r"\d+\.\d+\.\d+.*", __version__)
