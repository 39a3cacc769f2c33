"""Sizing the Panda (7 joints) at random configurations, the zero angles and singular poses
included, by every method: an answer (the sized design in sizing.csv) or a one-line reason
(exit 2), never a traceback."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from tempfile import TemporaryDirectory

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from isodesign.cli.app import main
from isodesign.description import load_robot

METHODS = ("convex", "nlp", "catalogue")
REDUNDANT_PENDING: set[str] = set()
"""Methods that do not size a redundant arm yet (they answer the Panda with a one-line reason,
which the property accepts). Drop a method from this set when it sizes one: the test that
asks it for a sized design then runs."""
LIMITS = load_robot("panda").joint_limits
READY = [0.0, 0.0, 0.0, -90.0, 0.0, 90.0, 45.0]
SINGULAR = (
    READY,  # q2 = 0: the axes of joints 1 and 3 aligned
    [0.0, -90.0, 0.0, -90.0, 0.0, 90.0, 45.0],
    [0.0, 30.0, 0.0, -120.0, 0.0, 0.0, 45.0],  # q6 = 0: the axes of joints 5 and 7 aligned
    [0.0] * 7,  # the zero angles (q4 = 0 is outside its limits: the elbow stretched)
)

SHORTLIST = ("eRob70F-50", "eRob80H-100", "eRob110H-100")
"""Three shipped parts allowed at every joint: 3**7 combinations, within the exact search's
limit without `max_nodes`."""


def _random_row(draw_unit: list[float]) -> list[float]:
    low, high = np.degrees(LIMITS[:, 0]), np.degrees(LIMITS[:, 1])
    return [float(v) for v in low + np.asarray(draw_unit) * (high - low)]


rows = st.one_of(
    st.sampled_from(SINGULAR),
    st.lists(st.floats(0.0, 1.0), min_size=7, max_size=7).map(_random_row),
)


def _study(method: str, values: list[list[float]], a_iso: float, payload: float) -> dict:
    sizing: dict[str, object] = {"method": method, "requirements": {"a_iso": a_iso}}
    if method == "catalogue":
        sizing["catalogue"] = "strain_wave_actuators"
        sizing["objective"] = "min_mass"
        sizing["motors_in_links"] = True
        sizing["allowed"] = {joint: list(SHORTLIST) for joint in range(1, 8)}
    return {
        "name": f"panda_{method}",
        "robot": "panda",
        "payload": {"mass": payload},
        "configurations": {"kind": "list", "units": "deg", "values": values},
        "analyses": ["isotropy"],
        "sizing": sizing,
        "output": {"plots": False},
    }


def _run(study: dict, capsys) -> tuple[int, str, str | None]:
    """Exit code, stderr, and the text of sizing.csv (bom.csv for a catalogue) when written."""
    with TemporaryDirectory() as folder:
        path = Path(folder) / "study.yaml"
        path.write_text(yaml.safe_dump(study))
        code = main(["run", str(path), "--out", str(Path(folder) / "out"), "--quiet"])
        written = [Path(folder) / "out" / name for name in ("sizing.csv", "bom.csv")]
        text = next((path.read_text() for path in written if path.exists()), None)
    err = capsys.readouterr().err
    return code, err, text


def _check_answer_or_reason(code: int, err: str, sized: str | None) -> None:
    assert "Traceback" not in err, err
    if code == 2:
        errors = [line for line in err.splitlines() if line.startswith("error: ")]
        assert len(errors) == 1 and len(errors[0]) > len("error: ") + 20, err
    elif code == 1:  # no design (the reason printed) or a design that misses the gate
        assert sized is not None or "sizing found no design: status infeasible" in err, err
    else:
        assert code == 0 and sized is not None, (code, err)


@pytest.mark.parametrize(
    "method",
    # the NLP re-verifies each of its designs on a freshly compiled model: ~20 s here
    [pytest.param(m, marks=pytest.mark.slow) if m == "nlp" else m for m in METHODS],
)
@settings(
    max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    values=st.lists(rows, min_size=1, max_size=3),
    a_iso=st.sampled_from([0.5, 2.0, 6.0]),
    payload=st.sampled_from([0.0, 3.0]),
)
@example(values=[READY], a_iso=2.0, payload=0.0)
@example(values=[SINGULAR[1]], a_iso=2.0, payload=0.0)
@example(values=[[0.0] * 7], a_iso=2.0, payload=3.0)
def test_every_method_gives_an_answer_or_a_one_line_reason(method, values, a_iso, payload, capsys):
    code, err, sized = _run(_study(method, values, a_iso, payload), capsys)
    _check_answer_or_reason(code, err, sized)


@pytest.mark.parametrize(
    "method",
    [
        pytest.param(
            method,
            marks=pytest.mark.skip(reason=f"{method} does not size a redundant arm yet"),
        )
        if method in REDUNDANT_PENDING
        else method
        for method in METHODS
    ],
)
def test_every_method_sizes_the_panda_at_regular_configurations(method, capsys):
    """Away from singular poses every method writes a sized design: a positive torque bound
    for each of the seven joints."""
    values = [
        [10.0, -30.0, 20.0, -120.0, 15.0, 100.0, 45.0],
        [-20.0, 20.0, -10.0, -90.0, 0.0, 80.0, 0.0],
    ]
    study = _study(method, values, 1.0, 0.0)
    code, err, sized = _run(study, capsys)
    assert code == 0 and sized is not None, err
    table = list(csv.DictReader(io.StringIO(sized)))
    assert [int(row["joint"]) for row in table] == list(range(1, 8))
    bound = "torque_bound [N*m]" if method != "catalogue" else "repeated_peak_torque [N*m]"
    assert all(float(row[bound]) > 0 for row in table)
