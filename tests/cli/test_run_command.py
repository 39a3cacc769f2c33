"""``isodesign run``: exit codes 0 / 1 / 2, one-line errors, nothing written on bad input."""

from __future__ import annotations

import copy
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REPO = Path(__file__).resolve().parents[2]

STUDY = {
    "name": "cli_small",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {
        "kind": "grid",
        "units": "deg",
        "joints": {
            "q1": 0,
            "q2": {"start": -60, "stop": 0, "num": 3},
            "q3": {"start": 120, "stop": 180, "num": 3},
            "q4": 0,
            "q5": 45,
            "q6": 0,
        },
    },
    "analyses": ["isotropy", "ab_curve"],
    "requirements": {"a_iso": {"min": 1.0}},
}


def write(folder: Path, **changes: object) -> Path:
    data = copy.deepcopy(STUDY)
    data.update(changes)
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_run_writes_everything(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path)), "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "cli_small: 9 configurations x 1 variant in 1 chunk," in stdout
    assert "requirements: a_iso >= 1 m/s^2 pass" in stdout
    for name in ("isotropy.csv", "ab_curve.csv", "report.md", "run.json", "study.normalised.yaml"):
        assert (out / name).is_file(), name
    assert (out / "isotropy.csv").read_text().count("\n") == 10
    assert (out / "plots" / "maps_base.png").is_file()
    assert '"command": [' in (out / "run.json").read_text()


def test_quiet_prints_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(write(tmp_path)), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_violated_requirement_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, requirements={"a_iso": {"min": 8.0}, "e_max": {"min": 0.1}})
    code = main(["run", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert "requirement a_iso >= 8 m/s^2 violated at" in err
    assert "variant base, config_id" in err and "q = [0, " in err and "limiting joint" in err
    assert "e_max" not in err, "only the violated requirement is listed"
    assert (tmp_path / "out" / "isotropy.csv").is_file(), "tables are written before the gate"
    assert code == 1


BAD = [
    (
        {"configurations": {"kind": "grid", "joints": {"q1": 0}}},
        r"study\.yaml: configurations\.joints\.q2: required",
    ),
    ({"variants": {"base": [1, 1]}}, r"study\.yaml: variants\.base: has 2 scale factors"),
    ({"robot": "missing/robot.yaml"}, r"study\.yaml: robot: robot file .* not found"),
    ({"requirement": {}}, r"study\.yaml: requirement: unknown key"),
    ({"configurations": {"kind": "random", "count": -1, "seed": 0}}, r"configurations\.count: "),
]


@pytest.mark.parametrize(("changes", "message"), BAD)
def test_bad_study_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, object], message: str
) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path, **changes)), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("error: ")
    assert re.search(message, err)
    assert not out.exists()


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--backend", "gpu"], r"--backend: unknown backend 'gpu'"),
        (["--workers", "0"], r"--workers: must be >= 1"),
        (
            ["--scheduler", "tcp://127.0.0.1:8786"],
            r"--scheduler: a scheduler address needs --backend dask",
        ),
    ],
)
def test_bad_options_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], options: list[str], message: str
) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path)), "--out", str(out), *options]) == 2
    assert re.search(message, capsys.readouterr().err)
    assert not out.exists()


def test_bad_input_leaves_an_existing_directory_unchanged(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path)), "--out", str(out), "--quiet"]) == 0
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*")}
    assert main(["run", str(write(tmp_path, tool=[0, 0])), "--out", str(out)]) == 2
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before


def test_console_script_runs_the_ci_study(tmp_path: Path) -> None:
    out = tmp_path / "ci"
    done = subprocess.run(
        [sys.executable, "-m", "isodesign.cli.app", "run", str(REPO / "studies" / "ci_smoke.yaml"), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""
    assert (out / "isotropy.csv").stat().st_size > 0 and (out / "run.json").stat().st_size > 0


def test_unreachable_scheduler_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    args = [
        "run",
        str(write(tmp_path)),
        "--out",
        str(out),
        "--backend",
        "dask",
        "--scheduler",
        "tcp://127.0.0.1:9",
    ]
    assert main(args) == 2
    assert "--scheduler: cannot connect to the Dask scheduler" in capsys.readouterr().err
    assert not out.exists()


def test_a_small_study_prints_every_row(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(write(tmp_path)), "--out", str(tmp_path / "out")]) == 0
    lines = capsys.readouterr().out.splitlines()
    header = next(i for i, line in enumerate(lines) if "a_iso [m/s^2]" in line)
    rows = [line for line in lines[header + 1 :] if line.split()[0] == "base"]
    assert [int(line.split()[1]) for line in rows] == list(range(9))


def test_a_large_study_prints_the_worst_case(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    values = [[0, -45 + k, 150, 0, 45, 0] for k in range(20)]
    path = write(tmp_path, configurations={"kind": "list", "units": "deg", "values": values})
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    stdout = capsys.readouterr().out
    assert "worst over the configurations (limiting joint @ config_id)" in stdout
    assert re.search(r"base\s+\d[\d.e+-]* \(j\d @ \d+\)", stdout)


@pytest.mark.parametrize("plots", [True, False])
def test_the_plot_process_started_with_the_command_ends_with_it(
    tmp_path: Path, plots: bool
) -> None:
    """``run`` forks its plot process before reading the study; it draws the plots, or stops at
    once for a study without plots or with bad input, and none is left behind."""
    import multiprocessing

    from isodesign.plots import process as plot_process

    out = tmp_path / "out"
    path = write(tmp_path, output={"plots": plots})
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    assert (out / "plots" / "maps_base.png").is_file() == plots
    assert not plot_process._READY and not multiprocessing.active_children()
    bad = write(tmp_path, analyses=["isotropy", "nonsense"])
    assert main(["run", str(bad), "--out", str(tmp_path / "bad"), "--quiet"]) == 2
    assert not plot_process._READY and not multiprocessing.active_children()
