"""A UR5 carrying 3 kg through a pick-and-place cycle, drives chosen from the shipped catalogue:
chosen by the momentary torque alone (the catalogue's old meaning of one torque figure), the
drives break a rating along the cycle or holding; chosen with the study's cycle and holding
(``sizing.requirements: {duty_cycles: [...], holding: true}``), every drive meets every rating.
Both are checked independently: pinocchio's ``rnea`` on the selected robot along the cycle's
``trajectories/<cycle>.csv`` (RMS by ``numpy.trapezoid``), its generalized gravity at every
configuration, against the datasheet figures read from the CSV file by ``csv``."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin
import yaml

from isodesign.description.robot import Payload
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

ROOT = Path(__file__).resolve().parents[2]
ROBOT = ROOT / "studies" / "examples" / "robots" / "ur5.yaml"
CATALOGUE = ROOT / "configs" / "catalogues" / "strain_wave_actuators.csv"
REPEATED, RATED, MOMENTARY = (
    "repeated_peak_torque [N*m]",
    "rated_torque [N*m]",
    "momentary_torque [N*m]",
)

STUDY = {
    "name": "ur5_3kg",
    "robot": str(ROBOT),
    "payload": {"mass": 3.0},
    "configurations": {
        "kind": "grid",
        "units": "deg",
        "joints": {
            "q1": 0,
            "q2": {"start": -105, "stop": -45, "num": 3},
            "q3": {"start": 90, "stop": 135, "num": 3},
            "q4": {"start": -90, "stop": 0, "num": 2},
            "q5": {"start": 75, "stop": 120, "num": 2},
            "q6": 0,
        },
    },
    "duty_cycles": {
        "pick_place": {
            "units": "deg",
            "waypoints": [
                {"q": [0, -60, 90, 0, 60, 0]},
                {"q": [40, -45, 70, 0, 70, 0], "dwell": 0.3, "payload": 3.0},
                {"q": [0, -60, 90, 0, 60, 0], "dwell": 0.3, "payload": 0.0},
            ],
            "limits": {
                "velocity": [90, 90, 90, 120, 120, 120],
                "acceleration": [180, 180, 180, 360, 360, 360],
                "jerk": [1800, 1800, 1800, 3600, 3600, 3600],
            },
            "sample_period": 0.004,
        }
    },
    "sizing": {
        "method": "catalogue",
        "objective": "min_mass",
        "requirements": {"a_iso": 5.0, "b_iso": 10.0, "e_max": 0.75},
        "motors_in_links": True,
    },
    "output": {"plots": False},
}


def datasheet() -> dict[str, dict[str, float]]:
    """Each row's figures as the CSV file gives them."""
    with CATALOGUE.open(newline="") as handle:
        return {
            row["part"]: {k: float(v) for k, v in row.items() if v and k.endswith("]")}
            for row in csv.DictReader(handle)
        }


def momentary_catalogue(folder: Path) -> Path:
    """The shipped catalogue with each repeated peak replaced by the momentary torque."""
    with CATALOGUE.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    path = folder / "momentary.csv"
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({**row, REPEATED: row[MOMENTARY]})
    return path


def run(folder: Path, catalogue: str, requirements: dict) -> tuple:
    data = yaml.safe_load(yaml.safe_dump(STUDY))
    data["sizing"]["catalogue"] = catalogue
    data["sizing"]["requirements"].update(requirements)
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    study = load_study(path)
    result = run_study(study, folder / "out")
    assert result.sizing.status == "optimal", result.sizing.message
    block = study.configurations.block(0, study.configurations.count)
    return result, block.q[block.in_limits], folder / "out"


def loads(robot, q: np.ndarray, out: Path) -> dict[str, np.ndarray]:
    """Per joint by pinocchio: the cycle's peak |tau|, RMS tau and peak |qd|, and holding."""
    cycle = pd.read_csv(out / "trajectories" / "pick_place.csv")
    t = cycle["t [s]"].to_numpy()
    qs, qds, qdds = (cycle.filter(regex=rf"^{s}\d+ ").to_numpy() for s in ("q", "qd", "qdd"))
    assert qs.shape[1] == qds.shape[1] == qdds.shape[1] == robot.dof
    mass = cycle["payload [kg]"].to_numpy()
    models = {}
    for m in np.unique(mass):  # the cycle's payload, a point mass at the tool point
        reference = build_pinocchio_model(robot.with_payload(Payload(float(m))))
        models[m] = (reference.model, reference.data)
    tau = np.array([pin.rnea(*models[mass[k]], qs[k], qds[k], qdds[k]) for k in range(t.size)])
    own = build_pinocchio_model(robot)  # the study's 3 kg
    holding = np.abs([pin.computeGeneralizedGravity(own.model, own.data, r) for r in q])
    return {
        "peak": np.abs(tau).max(axis=0),
        "rms": np.sqrt(np.trapezoid(tau**2, t, axis=0) / (t[-1] - t[0])),
        "speed": np.abs(qds).max(axis=0),
        "holding": holding.max(axis=0),
    }


def test_the_momentary_choice_breaks_a_rating_the_rated_choice_meets_every_one(tmp_path):
    sheet = datasheet()
    (tmp_path / "before").mkdir()
    (tmp_path / "after").mkdir()
    before, q, out = run(tmp_path / "before", str(momentary_catalogue(tmp_path)), {})
    parts = list(before.sizing.tables["bom"]["part"])
    need = loads(before.sizing.robot, q, out)
    rated = np.array([sheet[p][RATED] for p in parts])
    repeated = np.array([sheet[p][REPEATED] for p in parts])
    broken = (need["rms"] > rated) | (need["holding"] > rated) | (need["peak"] > repeated)
    assert broken.any(), "the momentary choice should break a rating"

    after, q, out = run(
        tmp_path / "after",
        "strain_wave_actuators",
        {"duty_cycles": ["pick_place"], "holding": True},
    )
    chosen = list(after.sizing.tables["bom"]["part"])
    assert chosen != parts
    need = loads(after.sizing.robot, q, out)
    for j, part in enumerate(chosen):
        figures = sheet[part]
        assert need["peak"][j] <= figures[REPEATED] * (1 + 1e-9), (j, part)
        assert need["rms"][j] <= figures[RATED] * (1 + 1e-9), (j, part)
        assert need["holding"][j] <= figures[RATED] * (1 + 1e-9), (j, part)
        assert need["speed"][j] <= figures["max_speed [rad/s]"] * (1 + 1e-9), (j, part)
    bom = after.sizing.tables["bom"]
    np.testing.assert_allclose(bom["holding_required [N*m]"], need["holding"], rtol=1e-6, atol=1e-9)


def test_a_sizing_cycle_the_study_does_not_have_is_one_line_exit_2(tmp_path, capsys):
    from isodesign.cli.app import main

    data = yaml.safe_load(yaml.safe_dump(STUDY))
    data["sizing"]["catalogue"] = "strain_wave_actuators"
    data["sizing"]["requirements"]["duty_cycles"] = ["pick_place", "wave"]
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert error == [
        f"error: {path}: sizing.requirements.duty_cycles.2: unknown duty cycle 'wave' "
        "(cycles: pick_place)"
    ]
