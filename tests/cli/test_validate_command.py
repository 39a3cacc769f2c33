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
