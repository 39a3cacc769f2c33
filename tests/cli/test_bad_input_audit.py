"""Bad input to ``analyse``, ``run`` and ``validate``: one line ``error: ...`` and exit 2.

One case per input found by the robustness audit: each printed a traceback, exited 1 or gave
a silent result before. ``run`` cases also check that no output directory was created.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REPO = Path(__file__).resolve().parents[2]
Q = "--q=0,33,-24,0,87,0"
STUDY: dict[str, Any] = {
    "name": "audit",
    "robot": "puma560",
    "configurations": {"kind": "list", "units": "deg", "values": [[0, 33, -24, 0, 87, 0]]},
    "output": {"plots": False},
}
GRID = {
    "kind": "grid",
    "joints": {
        "q1": 0,
        "q2": {"start": 0, "stop": 1, "num": 2},
        "q3": 1,
        "q4": 0,
        "q5": 1,
        "q6": 0,
    },
}
URDF = """<robot name="r"><link name="base"/><link name="l1"><inertial><mass value="1"/>
<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit effort="10" lower="-1" upper="1" velocity="1"/></joint></robot>"""


def study(**changes: Any) -> dict[str, Any]:
    data = copy.deepcopy(STUDY)
    data.update(changes)
    return data


def assert_one_error(code: int, err: str, expected: str) -> None:
    lines = [line for line in err.splitlines() if not line.startswith("warning:")]
    assert code == 2, err
    assert "Traceback" not in err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert expected in lines[0], lines[0]


ANALYSE_CASES = [
    ("unknown option", [Q, "--foo"], "No such option: --foo"),
    ("payload not a number", [Q, "--payload", "abc"], "Invalid value for '--payload'"),
    ("scale overflows the bounds", [Q, "--deg", "--scale", ",".join(["1e308"] * 6)], "--scale:"),
    (
        "tiny scale",
        [Q, "--deg", "--scale", "1e-300,1,1,1,1,1"],
        "--scale: scale factors must lie in",
    ),
    ("huge payload overflows", [Q, "--deg", "--payload", "1e300"], "out of range"),
    ("scale below the range", [Q, "--deg", "--scale", "1e-30,1,1,1,1,1"], "must lie in [1e-06"),
    # an analysis error names the option it came from
    ("zero scale", [Q, "--deg", "--scale", "1,1,1,1,1,0"], "error: --scale: scale factors must"),
    ("negative weight", [Q, "--deg", "--weights", "1,1,1,1,1,-1"], "error: --weights: weights"),
    ("negative payload", [Q, "--deg", "--payload", "-2"], "error: --payload: payload mass must"),
]


@pytest.mark.parametrize(
    ("args", "expected"), [c[1:] for c in ANALYSE_CASES], ids=[c[0] for c in ANALYSE_CASES]
)
def test_analyse_bad_input(
    args: list[str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["analyse", "puma560", *args])
    assert_one_error(code, capsys.readouterr().err, expected)


def test_analyse_task_larger_than_the_arm_names_it(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["analyse", "planar3", "--q=0,0.5,0.5", "--task", "vx,vy,vz,wz"])
    assert_one_error(code, capsys.readouterr().err, "has 4 components but the arm has 3 joints")


@pytest.mark.parametrize(
    ("argv", "expected"),
    [(["foo"], "No such command 'foo'"), (["run"], "Missing argument 'study'")],
    ids=["unknown command", "missing argument"],
)
def test_usage_errors(argv: list[str], expected: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert_one_error(main(argv), capsys.readouterr().err, expected)


def test_no_arguments_prints_help_without_traceback(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and "Usage" in captured.out + captured.err


RUN_CASES: list[tuple[str, Any, list[str], dict[str, str], str]] = [
    ("seed -1", study(configurations={"kind": "random", "count": 2, "seed": -1}), [], {},
     "configurations.seed"),
    ("grid num 1e20", study(configurations={**GRID, "joints": {**GRID["joints"],
     "q2": {"start": 0, "stop": 1, "num": 10**20}}}), [], {}, "configurations.joints: the grid has"),
    ("boolean joint value", study(configurations={**GRID, "joints": {**GRID["joints"], "q1": True}}),
     [], {}, "configurations.joints.q1: expected a number"),
    ("boolean list value", study(configurations={**STUDY["configurations"],
     "values": [[True, 0, 0, 0, 0, 0]]}), [], {}, "configurations.values.1.1"),
    ("float_format %d", study(output={"float_format": "%d"}), [], {}, "output.float_format"),
    ("float_format %%", study(output={"float_format": "%.3g%%"}), [], {}, "output.float_format"),
    ("variant scale inf", study(variants={"a": [float("inf"), 1, 1, 1, 1, 1]}), [], {},
     "variants.a.1: Input should be a finite number"),
    ("variant scale 1e308", study(variants={"a": [1e308] * 6}), [], {}, "variants.a: scale factors must lie in"),
    ("variant scale 1e-300", study(variants={"a": [1e-300] + [1] * 5}), [], {}, "variants.a: scale factors must lie in"),
    ("variant tool nan", study(variants={"a": {"tool": [float("nan"), 0, 0]}}), [], {},
     "variants.a.tool.1"),
    ("variant payload inf", study(variants={"a": {"payload": {"mass": float("inf")}}}), [], {},
     "variants.a.payload.mass"),
    ("payload inertia negative", study(payload={"mass": 1, "inertia": [-1, -1, -1]}), [], {},
     "payload.inertia: inertia matrix must be positive semi-definite"),
    ("payload inertia not symmetric",
     study(payload={"mass": 1, "inertia": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]}), [], {},
     "payload.inertia: inertia matrix is not symmetric"),
    ("velocity weights inf", study(velocity_weights=[float("inf"), 1, 1, 1, 1, 1]), [], {},
     "velocity_weights.1"),
    ("tool nan names tool", study(tool=[float("nan"), 0, 0]), [], {}, "s.yaml: tool.1"),
    ("requirement min nan", study(requirements={"a_iso": {"min": float("nan")}}), [], {},
     "requirements.a_iso.min"),
    ("sizing requirement inf", study(sizing={"requirements": {"a_iso": float("inf")}}), [], {},
     "s.yaml: sizing.requirements.a_iso"),
    ("variant key not text", study(variants={1: [1] * 6}), [], {}, "variants.1: "),
    ("study is a directory", None, [], {}, "is a directory"),
    ("bad scheduler address", study(), ["--backend", "dask", "--scheduler", "notanaddress"], {},
     "--scheduler: cannot connect"),
    ("--out below a file", study(), ["--out", "f.txt/sub"], {"f.txt": "x"}, "--out: "),
]  # fmt: skip


@pytest.mark.parametrize(
    ("data", "args", "files", "expected"),
    [c[1:] for c in RUN_CASES],
    ids=[c[0] for c in RUN_CASES],
)
def test_run_bad_input(
    data: Any,
    args: list[str],
    files: dict[str, str],
    expected: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    target = tmp_path / "s.yaml"
    if data is None:
        target.mkdir()
    else:
        target.write_text(yaml.safe_dump(data))
    before = set(tmp_path.iterdir())
    code = main(["run", str(target), *args])
    assert_one_error(code, capsys.readouterr().err, expected)
    assert set(tmp_path.iterdir()) == before  # no results/ or --out directory


def test_robot_file_complex_arithmetic(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot = yaml.safe_load((REPO / "configs" / "robots" / "planar3.yaml").read_text())
    robot["joints"][0]["mass"] = "(-1)**0.5"
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(robot))
    code = main(["validate", str(tmp_path / "r.yaml")])
    assert_one_error(code, capsys.readouterr().err, "r.yaml: joints.1.mass: cannot read")


def test_validate_urdf_robot_without_joints(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "u.urdf").write_text(URDF)
    robot = {"name": "u", "urdf": "u.urdf", "tip": "l1", "task": ["wz"]}
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(robot))
    assert main(["validate", str(tmp_path / "r.yaml")]) == 0
    assert "r.yaml: ok (robot 'u', 1 joint)" in capsys.readouterr().out


def test_validate_urdf_tip_at_the_root(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "u.urdf").write_text(URDF)
    (tmp_path / "r.yaml").write_text(yaml.safe_dump({"name": "u", "urdf": "u.urdf", "tip": "base"}))
    code = main(["validate", str(tmp_path / "r.yaml")])
    assert_one_error(code, capsys.readouterr().err, "r.yaml: tip: frame 'base' is fixed")


def test_validate_a_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["validate", str(tmp_path)])
    assert_one_error(code, capsys.readouterr().err, "is a directory, not a file")
