"""``isodesign analyse``: summary, JSON, and one-line errors with exit code 2."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys

import pytest
import yaml

from isodesign.cli.app import main

Q = "--q=0.3,-0.9,0.5,0.4,0.8,-0.3"
JSON_KEYS = {
    "a_iso", "a_limit_joint", "b_iso", "b_limit_joint", "e_max", "e_limit_joint",
    "kappa_Ev", "kappa_Ew", "status", "ab_curve",
}  # fmt: skip


def test_json_output_is_one_object_with_the_documented_keys(capsys):
    assert main(["analyse", "puma560", Q, "--tool", "0,0,0.1524", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= JSON_KEYS and data["status"] == "ok"
    assert data["ab_curve"][0]["b"] == 0.0 and data["ab_curve"][0]["a"] == pytest.approx(
        data["a_iso"]
    )
    assert data["ab_curve"][-1]["a"] == 0.0 and data["ab_curve"][-1]["b"] == pytest.approx(
        data["b_iso"]
    )
    assert 1 <= data["a_limit_joint"] <= 6


def test_degrees_scale_weights_and_payload_are_applied(capsys):
    assert main(["analyse", "puma560", Q, "--json"]) == 0
    base = json.loads(capsys.readouterr().out)
    degrees = "--q=17.188733853924695,-51.56620156177409,28.64788975654116,22.918311805232928,45.836623610465856,-17.188733853924695"
    options = [
        "--deg",
        "--scale",
        "2,2,2,2,2,2",
        "--weights",
        "1,1,1,2,2,2",
        "--payload",
        "0.5",
        "--json",
    ]
    assert main(["analyse", "puma560", degrees, *options]) == 0
    changed = json.loads(capsys.readouterr().out)
    assert changed["q"] == pytest.approx(base["q"])
    assert changed["a_iso"] > base["a_iso"]


def test_readable_summary_names_the_limiting_joints(capsys):
    assert main(["analyse", "puma560", Q]) == 0
    out = capsys.readouterr().out
    assert "a (isotropic linear acc.)" in out and "limited by joint" in out and "kappa(E_v)" in out


def test_singular_configuration_reports_null_values(capsys):
    assert main(["analyse", "puma560", "--q=0.3,-0.9,0.5,0.4,0,-0.3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "singular" and data["a_iso"] is None and data["ab_curve"] == []


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["puma560", "--q=0.1,0.2,0.3"], "--q needs 6 values"),
        (["puma560", "--q=0.1,zero,0.3,0,0,0"], "--q must be comma-separated numbers"),
        (["puma560", Q, "--tool", "0,0"], "--tool needs 3 values"),
        (["puma560", Q, "--scale", "1,1,1,1,1,-1"], "scale factors must be positive"),
        (["puma560", Q, "--weights", "1,1"], "--weights needs 6 values"),
        (["no_such_robot.yaml", Q], "not found"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(capsys, arguments, message):
    assert main(["analyse", *arguments]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0]
    assert captured.out == ""


def test_console_script_prints_json():
    script = shutil.which("isodesign")
    launcher = [script] if script else [sys.executable, "-m", "isodesign.cli.app"]
    command = [*launcher, "analyse", "puma560", Q, "--json"]
    done = subprocess.run(command, capture_output=True, text=True, check=False, timeout=120)
    assert done.returncode == 0, done.stderr
    assert set(json.loads(done.stdout)) >= JSON_KEYS


def test_joints_outside_the_robot_limits_are_named(capsys):
    # PUMA joint 5 is limited to +-100 deg; 120 deg is analysed but flagged
    assert main(["analyse", "puma560", "--q=0,33,-24,0,120,0", "--deg", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["joints_outside_limits"] == [5]
    assert "warning: joint(s) 5 outside the robot file's limits" in captured.err


def test_joints_within_limits_give_an_empty_list(capsys):
    assert main(["analyse", "puma560", Q, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["joints_outside_limits"] == []


def test_a_configuration_outside_the_limits_has_the_status_run_gives_it(tmp_path, capsys):
    """analyse still computes the values at PUMA q5 = 120 deg (limit +-100 deg), but its status,
    text and JSON, is the one `isodesign run` writes for that configuration."""
    study = {
        "name": "outside",
        "robot": "puma560",
        "configurations": {"kind": "list", "units": "deg", "values": [[0, 33, -24, 0, 120, 0]]},
        "output": {"plots": False},
    }
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(study))
    assert main(["run", str(tmp_path / "study.yaml"), "--out", str(tmp_path / "out")]) == 0
    with (tmp_path / "out" / "isotropy.csv").open() as table:
        (row,) = csv.DictReader(table)
    capsys.readouterr()
    assert main(["analyse", "puma560", "--q=0,33,-24,0,120,0", "--deg", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == row["status"] == "out_of_limits"
    assert data["a_iso"] > 0 and data["joints_outside_limits"] == [5]
    assert main(["analyse", "puma560", "--q=0,33,-24,0,120,0", "--deg"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.endswith("status out_of_limits (joint 5 outside the limits; values computed)")
