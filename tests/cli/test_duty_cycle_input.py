"""Bad duty-cycle input to ``validate`` and ``run``: one line ``error: ...`` naming the file,
key and row, exit 2, and no output folder."""

from __future__ import annotations

import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REST = [0, -60, 90, 0, 60, 0]
STUDY: dict[str, Any] = {
    "name": "duty_input",
    "robot": "puma560",
    "configurations": {"kind": "list", "units": "deg", "values": [REST]},
    "output": {"plots": False},
    "duty_cycles": {
        "pick": {
            "units": "deg",
            "waypoints": [{"q": REST}, {"q": [40, -45, 70, 0, 70, 0], "dwell": 0.3, "payload": 3}],
            "limits": {"velocity": [90] * 6, "acceleration": [180] * 6, "jerk": [1800] * 6},
        },
        "log": {"file": "cycle.csv"},
    },
}
HEADER = "t [s]," + ",".join(f"q{j} [rad]" for j in range(1, 7))
LOG = "\n".join([HEADER, *(f"{0.1 * k:.1f},{0.01 * k},-1.0,1.5,0,1,0" for k in range(6))]) + "\n"


def pick(change: Callable[[dict[str, Any]], None]) -> Callable[[dict[str, Any]], None]:
    return lambda data: change(data["duty_cycles"]["pick"])


def _replaced(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


CASES: list[tuple[str, Callable[[dict[str, Any]], None] | None, str, str]] = [
    ("time not increasing", None, _replaced(LOG, "\n0.3,", "\n0.1,"),
     "cycle.csv: t [s]: line 5: time 0.1 s is not after the previous row's 0.2 s"),
    ("NaN in a joint column", None, _replaced(LOG, "0.2,0.02,", "0.2,nan,"),
     "cycle.csv: q1 [rad]: line 4: 'nan' is not a finite number"),
    ("five joint columns for six joints", None,
     "t [s],q1 [rad],q2 [rad],q3 [rad],q4 [rad],q5 [rad]\n0,0,0,0,0,0\n0.1,0,0,0,0,0\n",
     "cycle.csv: q5: columns q1..q5 give 5 joints, robot 'PUMA 560 (AKB 1986)' has 6"),
    ("logged sample outside the joint limits", None, _replaced(LOG, "0.4,0.04,", "0.4,3.0,"),
     "cycle.csv: q1 [rad]: line 6: 3 rad is outside joint 1's limits"),
    ("five values in a waypoint", pick(lambda c: c["waypoints"][1].update(q=[1, 2, 3, 4, 5])),
     LOG, "s.yaml: duty_cycles.pick.waypoints.2.q: 5 joint values given, the robot has 6"),
    ("waypoint outside the joint limits",
     pick(lambda c: c["waypoints"][1].update(q=[170, -45, 70, 0, 70, 0])), LOG,
     "s.yaml: duty_cycles.pick.waypoints.2.q: joint 1 at 170 deg is outside its limits "
     "[-160, 160] deg"),
    ("zero velocity limit", pick(lambda c: c["limits"].update(velocity=[90, 0, 90, 90, 90, 90])),
     LOG, "s.yaml: duty_cycles.pick.limits.velocity.2: Input should be greater than 0"),
    ("negative jerk limit", pick(lambda c: c["limits"].update(jerk=[-1] * 6)), LOG,
     "s.yaml: duty_cycles.pick.limits.jerk.1: Input should be greater than 0"),
    ("limits for five joints", pick(lambda c: c["limits"].update(acceleration=[180] * 5)), LOG,
     "s.yaml: duty_cycles.pick.limits.acceleration: 5 values given, one per joint (6)"),
    ("unknown cycle in the requirements",
     lambda d: d.update(requirements={"duty_cycles": ["pick", "place"]}), LOG,
     "s.yaml: requirements.duty_cycles.2: unknown duty cycle 'place' (cycles: pick, log)"),
    ("a gate on a robot without rated torques",
     lambda d: d.update(requirements={"duty_cycles": ["pick"]}), LOG,
     "s.yaml: requirements.duty_cycles: joint 1 (waist) has no rated_torque"),
    ("holding on a robot without rated torques", lambda d: d.update(requirements={"holding": True}),
     LOG, "s.yaml: requirements.holding: joint 1 (waist) has no rated_torque"),
    ("cycle file missing", lambda d: d["duty_cycles"]["log"].update(file="absent.csv"), LOG,
     "s.yaml: duty_cycles.log.file: cycle file"),
    ("unknown units", pick(lambda c: c.update(units="grad")), LOG,
     "s.yaml: duty_cycles.pick.units: Input should be 'deg' or 'rad'"),
    ("one waypoint", pick(lambda c: c.update(waypoints=c["waypoints"][:1])), LOG,
     "s.yaml: duty_cycles.pick.waypoints: List should have at least 2 items"),
    ("negative payload in the log", None,
     HEADER + ",payload [kg]\n0,0,-1,1.5,0,1,0,0\n0.1,0,-1,1.5,0,1,0,-2\n",
     "cycle.csv: payload [kg]: line 3: payload mass -2 kg must be >= 0"),
]  # fmt: skip


def _write(folder: Path, change: Callable[[dict[str, Any]], None] | None, log: str) -> Path:
    data = copy.deepcopy(STUDY)
    if change is not None:
        change(data)
    (folder / "cycle.csv").write_text(log)
    target = folder / "s.yaml"
    target.write_text(yaml.safe_dump(data, sort_keys=False))
    return target


def _one_error(code: int, err: str, expected: str) -> None:
    lines = [line for line in err.splitlines() if not line.startswith(("warning:", "notice:"))]
    assert code == 2, err
    assert "Traceback" not in err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert expected in lines[0], lines[0]


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize(
    ("change", "log", "expected"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_bad_duty_cycle_input_is_one_line_and_exit_2(
    command: str,
    change: Callable[[dict[str, Any]], None] | None,
    log: str,
    expected: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    target = _write(tmp_path, change, log)
    before = set(tmp_path.iterdir())
    code = main([command, str(target)])
    _one_error(code, capsys.readouterr().err, expected)
    assert set(tmp_path.iterdir()) == before  # no results/ folder


def test_the_unchanged_study_is_valid(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The cases above fail on their one change, not on the base study."""
    monkeypatch.chdir(tmp_path)
    target = _write(tmp_path, None, LOG)
    assert main(["validate", str(target)]) == 0, capsys.readouterr().err
