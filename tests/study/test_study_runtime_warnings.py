"""A study of a redundant arm through the aligned axes of joints 1 and 3 (absent faces) runs,
from the command line, without a numpy RuntimeWarning, and writes finite values there."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from study_support import write_study

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

PANDA_STUDY = {
    "name": "panda_aligned",
    "robot": "panda",
    "variants": {
        "full": {"scale": [1] * 7},
        "position": {"scale": [1] * 7, "task": ["vx", "vy", "vz"]},
    },
    "configurations": {
        "kind": "grid",
        "units": "deg",
        "joints": {
            "q1": 0,
            "q2": {"start": -15, "stop": 15, "num": 3},
            "q3": 0,
            "q4": {"start": -130, "stop": -50, "num": 2},
            "q5": 0,
            "q6": 90,
            "q7": 45,
        },
    },
    "analyses": ["isotropy", "ab_curve"],
    "output": {"map_axes": ["q2", "q4"], "plots": False},
}
"""The shipped Panda study's plane, coarse, through q2 = 0 (joint 1 and 3 axes aligned)."""


def test_panda_study_through_aligned_axes_warns_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write_study(tmp_path, PANDA_STUDY)), "--out", str(out)]) == 0
    assert "RuntimeWarning" not in capsys.readouterr().err
    with (out / "isotropy.csv").open() as table:
        rows = list(csv.DictReader(table))
    assert len(rows) == 12
    aligned = [row for row in rows if float(row["q2 [rad]"]) == 0.0]
    assert len(aligned) == 4 and all(row["status"] == "ok" for row in aligned)
    for row in aligned:
        assert np.isfinite(float(row["e_max [-]"])) and float(row["a_iso [m/s^2]"]) > 0.0
