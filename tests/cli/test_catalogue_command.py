"""``isodesign run`` / ``validate`` with a catalogue sizing block: bad catalogues exit 2 with one
line naming the file, row and column; an infeasible catalogue exits 1 naming joint,
configuration and shortfall; a selection prints its BOM."""

from __future__ import annotations

import copy
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from isodesign.cli.app import main

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "configs" / "catalogues" / "strain_wave_actuators.csv"
STUDY = {
    "name": "cli_catalogue",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {"kind": "list", "units": "deg", "values": [[0, 33, -24, 0, 87, 0]]},
    "sizing": {
        "method": "catalogue",
        "catalogue": "drives.csv",
        "objective": "min_mass",
        "requirements": {"a_iso": 1.0, "b_iso": 5.0, "e_max": 0.2},
    },
}
pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")


def write(folder: Path, catalogue_text: str | None = None, **sizing: object) -> Path:
    data = copy.deepcopy(STUDY)
    data["sizing"].update(sizing)
    if catalogue_text is None:
        shutil.copy(SHIPPED, folder / "drives.csv")
    else:
        (folder / "drives.csv").write_text(catalogue_text)
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def shipped_with(row: int, column: str, value: str) -> str:
    lines = SHIPPED.read_text().splitlines()
    header = lines[0].split(",")
    cells = lines[row - 1].split(",")
    cells[header.index(column)] = value
    lines[row - 1] = ",".join(cells)
    return "\n".join(lines) + "\n"


BAD = [
    (
        lambda: shipped_with(3, "mass [kg]", "-0.77"),
        r"drives\.csv: row 3, column 'mass \[kg\]': must be a positive number, got -0\.77",
    ),
    (
        lambda: shipped_with(5, "max_speed [rad/s]", ""),
        r"drives\.csv: row 5, column 'max_speed \[rad/s\]': is empty",
    ),
    (
        lambda: SHIPPED.read_text().replace("repeated_peak_torque [N*m]", "peak_torque [N*m]"),
        r"drives\.csv: row 1: column 'peak_torque \[N\*m\]' is ambiguous: .*"
        r"'repeated_peak_torque \[N\*m\]'.*'momentary_torque \[N\*m\]'",
    ),
    (
        lambda: SHIPPED.read_text().replace("max_speed [rad/s]", "max_speed [rpm]"),
        r"drives\.csv: row 1: column 'max_speed \[rpm\]' has the wrong unit",
    ),
    (
        lambda: SHIPPED.read_text().replace("eRob70F-80,", "eRob70F-50,"),
        r"drives\.csv: row 3, column 'part': duplicate part name 'eRob70F-50' \(first in row 2\)",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD)
@pytest.mark.parametrize("command", ["run", "validate"])
def test_bad_catalogue_exits_2_with_one_line(tmp_path, capsys, text, message, command):
    out = tmp_path / "out"
    study = write(tmp_path, text())
    args = [command, str(study)] + (["--out", str(out)] if command == "run" else [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert re.search(message, err), err
    assert not out.exists()


@pytest.mark.parametrize(
    ("sizing", "message"),
    [
        ({"allowed": {2: ["no-such-part"]}}, r"study\.yaml: sizing\.allowed\.2: part 'no-such"),
        ({"allowed": {9: ["eRob70F-50"]}}, r"sizing\.allowed\.9: joint 9 does not exist"),
        ({"objective": "min_cost"}, r"sizing\.objective: min_cost needs a cost for every part"),
        ({"objective": "max_scale"}, r"objective max_scale needs method convex"),
        ({"caps": [1, 1, 1, 1, 1, 1]}, r"caps is not used by method catalogue"),
        ({"catalogue": "missing.csv"}, r"missing\.csv: catalogue file not found"),
        ({"method": "convex", "objective": "min_cost"}, r"catalogue is only used by method"),
        ({"allowed": {0: ["eRob70F-50"]}}, r"allowed: joints are numbered from 1"),
        ({"motors_in_links": "maybe"}, r"sizing\.motors_in_links"),
    ],
)
def test_bad_sizing_keys_exit_2(tmp_path, capsys, sizing, message):
    assert main(["run", str(write(tmp_path, **sizing)), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and re.search(message, err), err


@pytest.mark.parametrize("study", [{"robot": "panda", "tool": None}, {"task": ["vx", "vy", "vz"]}])
def test_redundant_arms_and_reduced_tasks_validate_for_the_selection(tmp_path, capsys, study):
    """The selection serves them too (the coupled search): validation passes."""
    path = write(tmp_path)
    data = yaml.safe_load(path.read_text())
    data.update({k: v for k, v in study.items() if v is not None})
    data = {k: v for k, v in data.items() if k not in study or study[k] is not None}
    data["configurations"] = {"kind": "random", "count": 2, "seed": 1}
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err


def test_infeasible_catalogue_exits_1_naming_joint_configuration_and_shortfall(tmp_path):
    study = write(tmp_path, requirements={"a_iso": 50.0})
    done = subprocess.run(
        [sys.executable, "-m", "isodesign", "run", str(study), "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=300, check=False, cwd=REPO,
    )  # fmt: skip
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert re.search(
        r"status infeasible\n  no combination of the allowed parts meets the requirements: "
        r"joint \d .*needs [\d.]+ N\*m at configuration 0 \(q = \[0, 33, -24, 0, 87, 0\] deg\), "
        r"driven by \w+ \(acceleration .* N\*m\), and its repeated peak gives [\d.]+ N\*m "
        r"\(short by",
        done.stderr,
    ), done.stderr
    report = (tmp_path / "o" / "report.md").read_text()
    assert "sizing (catalogue, min_mass): infeasible." in report and "short by" in report


def test_requirements_on_an_unselected_design_fail_with_the_reason(tmp_path):
    path = write(tmp_path, requirements={"a_iso": 50.0})
    data = yaml.safe_load(path.read_text())
    data["requirements"] = {"a_iso": {"min": 1.0}, "variants": ["selected"]}
    path.write_text(yaml.safe_dump(data))
    done = subprocess.run(
        [sys.executable, "-m", "isodesign", "run", str(path), "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=300, check=False, cwd=REPO,
    )  # fmt: skip
    assert done.returncode == 1, done.stderr
    report = (tmp_path / "o" / "report.md").read_text()
    for text in (done.stderr, report):
        assert "violated at 0" not in text and "does not exist" not in text
        assert re.search(
            r"requirement a_iso >= 1 m/s\^2 not met: no design was selected, so variant "
            r"'selected' was not analysed; sizing infeasible: no combination of the allowed "
            r"parts meets the requirements: joint \d .*short by",
            text,
        ), text
    assert "| a_iso >= 1 m/s^2 | **FAIL** (no `selected`) | 0 | 0 | n/a |" in report


def test_selection_prints_the_bom(tmp_path, capsys):
    assert main(["run", str(write(tmp_path)), "--out", str(tmp_path / "o")]) == 0
    stdout = capsys.readouterr().out
    assert "selected drives (bom.csv):" in stdout and "total: " in stdout
    assert (tmp_path / "o" / "bom.csv").is_file()


def test_the_document_shows_what_the_shipped_example_prints(tmp_path, capsys):
    """The catalogue document's example is the run's output (timing and folder aside), and the
    robot file's missing drives are not noted: the selection supplies them."""
    readme = (REPO / "docs" / "catalogue-selection.md").read_text()
    command = "$ isodesign run studies/examples/ur5_catalogue_drives.yaml\n"
    shown = readme[readme.index(command) + len(command) :].split("```")[0].splitlines()
    example = REPO / "studies" / "examples" / "ur5_catalogue_drives.yaml"
    assert main(["run", str(example), "--out", str(tmp_path / "o")]) == 0
    out, err = capsys.readouterr()
    assert err == ""

    def timing_and_folder_aside(lines: list[str]) -> list[str]:
        head = re.sub(r"(chunks?), (?:[\d.]+|…) s -> .*", r"\1, T s -> OUT", lines[0])
        return [head, *(line.rstrip() for line in lines[1:])]

    assert timing_and_folder_aside(out.splitlines()) == timing_and_folder_aside(shown)


@pytest.mark.parametrize("quiet", [[], ["--quiet"]])
def test_a_speed_that_looks_like_rpm_is_one_warning_line_of_the_run(tmp_path, capsys, quiet):
    """eRob70F-50 at 60 rad/s (its 60 rpm) and ratio 50: 3000 rad/s, 28,648 rpm at the motor."""
    study = write(tmp_path, shipped_with(2, "max_speed [rad/s]", "60"))
    main(["run", str(study), "--out", str(tmp_path / "out"), *quiet])
    err = capsys.readouterr().err
    assert [line for line in err.splitlines() if "rpm" in line] == [
        f"warning: {tmp_path / 'drives.csv'}: row 2: max_speed 60 rad/s at ratio 50 implies "
        "28,648 rpm at the motor: was 60 rpm meant (6.28 rad/s)?"
    ]
    assert "UserWarning" not in err
