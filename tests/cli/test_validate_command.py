"""``isodesign validate``: robot and study files told apart by their keys."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REPO = Path(__file__).resolve().parents[2]


def test_shipped_files_are_valid(capsys: pytest.CaptureFixture[str]) -> None:
    files = [REPO / "configs" / "robots" / "puma560.yaml", REPO / "studies" / "ci_smoke.yaml",
             REPO / "studies" / "puma560_workspace.yaml"]  # fmt: skip
    assert main(["validate", *map(str, files)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("ok (robot 'PUMA 560 (AKB 1986)', 6 joints)")
    assert "study 'ci_smoke', 36 configurations, variants base, plus15" in out[1]
    assert "study 'puma560_workspace', 16170 configurations" in out[2]


def test_bad_files_exit_2_with_one_line_each(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    study = yaml.safe_load((REPO / "studies" / "ci_smoke.yaml").read_text())
    study["variants"]["plus15"] = [1, 1.15]
    (tmp_path / "bad_study.yaml").write_text(yaml.safe_dump(study))
    (tmp_path / "other.yaml").write_text("title: neither\n")
    robot = yaml.safe_load(
        (REPO / "configs" / "robots" / "puma560.yaml").read_text().replace("*deg", "")
    )
    robot["joints"][0]["mas"] = 1.0
    (tmp_path / "bad_robot.yaml").write_text(yaml.safe_dump(robot))
    files = ["bad_study.yaml", "other.yaml", "bad_robot.yaml"]
    code = main(
        ["validate", str(REPO / "studies" / "ci_smoke.yaml"), *(str(tmp_path / f) for f in files)]
    )
    captured = capsys.readouterr()
    assert code == 2
    assert "ci_smoke.yaml: ok" in captured.out
    errors = [line for line in captured.err.splitlines() if line.startswith("error: ")]
    assert len(errors) == 3 and "Traceback" not in captured.err
    assert "bad_study.yaml: variants.plus15: has 2 scale factors" in errors[0]
    assert "other.yaml: neither a robot file (has `joints`) nor a study file" in errors[1]
    assert "bad_robot.yaml: joints.1.mas" in errors[2]


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(tmp_path / "nope.yaml")]) == 2
    assert "nope.yaml: file not found" in capsys.readouterr().err


def test_example_studies_are_valid(capsys: pytest.CaptureFixture[str]) -> None:
    examples = sorted((REPO / "studies" / "examples").glob("*.yaml"))
    assert examples
    assert main(["validate", *map(str, examples)]) == 0
    assert capsys.readouterr().out.count(": ok (study ") == len(examples)


def test_a_built_in_robot_name_is_validated(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "puma560"]) == 0
    assert "puma560: ok (built-in robot" in capsys.readouterr().out


def test_an_unknown_name_is_a_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "puma999"]) == 2
    assert "puma999: file not found" in capsys.readouterr().err


def _csv(path: Path, rows: list[list[object]]) -> Path:
    path.write_text("\n".join(",".join(str(cell) for cell in row) for row in rows) + "\n")
    return path


MOTOR_HEADER = ["part", "vendor", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
                "max_speed [rad/s]", "rotor_inertia [kg*m^2]", "mass [kg]", "source"]  # fmt: skip
GEARHEAD_HEADER = ["part", "vendor", "ratio [-]", "repeated_peak_torque [N*m]",
                   "rated_torque [N*m]", "max_input_speed [rad/s]", "input_inertia [kg*m^2]",
                   "mass [kg]", "efficiency [-]", "source"]  # fmt: skip


def test_catalogues_are_validated_by_their_columns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The shipped actuator catalogue, a motor file and a gearhead file, told apart by their
    columns and checked row by row as the sizing reads them."""
    motors = _csv(
        tmp_path / "motors.csv", [MOTOR_HEADER, ["M1", "V", 0.5, 0.2, 800, 2e-5, 0.4, "m"]]
    )
    gears = _csv(
        tmp_path / "gears.csv",
        [GEARHEAD_HEADER, ["G1", "V", 100, 120, 50, 600, 1e-5, 0.5, 0.8, "g"],
         ["G2", "V", 50, 60, 25, 600, 1e-5, 0.4, 0.9, "g"]],
    )  # fmt: skip
    shipped = REPO / "configs" / "catalogues" / "strain_wave_actuators.csv"
    assert main(["validate", str(shipped), str(motors), str(gears)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("ok (catalogue of 30 integrated actuators)")
    assert out[1].endswith("ok (catalogue of 1 motor)")
    assert out[2].endswith("ok (catalogue of 2 gearheads)")


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        (
            [GEARHEAD_HEADER, ["G1", "V", 100, 120, 50, 600, 1e-5, 0.5, 1.2, "g"]],
            "gears.csv: row 2, column 'efficiency [-]': must lie in (0, 1], got 1.2",
        ),
        (
            [MOTOR_HEADER, ["M1", "V", 0.5, 0.2, "fast", 2e-5, 0.4, "m"]],
            "gears.csv: row 2, column 'max_speed [rad/s]': 'fast' is not a number",
        ),
        (
            [["part", "vendor", "torque"]],
            "gears.csv: row 1: neither integrated actuators (a 'gear_ratio [-]' column)",
        ),
        ([], "gears.csv: the catalogue file is empty"),
    ],
)
def test_a_bad_catalogue_names_file_row_and_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], rows: list[list[object]], message: str
) -> None:
    path = _csv(tmp_path / "gears.csv", rows) if rows else tmp_path / "gears.csv"
    if not rows:
        path.write_text("")
    assert main(["validate", str(path)]) == 2
    assert message in capsys.readouterr().err
