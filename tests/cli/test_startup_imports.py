"""Commands that need no solver import none: ``--help``, ``validate``, and a study run without
sizing or plots import neither cvxpy (nor Clarabel) nor, for a DH robot, pinocchio, nor, once
the robot's compiled dynamics are in the cache, CasADi.

Each command runs in a fresh interpreter, which then reports the heavy packages it has loaded.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
SOLVERS = ("cvxpy", "clarabel", "pinocchio")
HEAVY = (*SOLVERS, "pydantic", "casadi", "matplotlib", "pandas")

PROBE = """
import contextlib, io, sys
from isodesign.cli.app import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    code = main({argv!r})
print(code)
print(" ".join(name for name in {solvers!r} if name in sys.modules))
"""


def _loaded_after(
    argv: list[str], cwd: Path, names: tuple[str, ...] = HEAVY
) -> tuple[int, set[str]]:
    environment = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(REPO)}
    completed = subprocess.run(
        [sys.executable, "-c", PROBE.format(argv=argv, solvers=names)],
        cwd=cwd,
        env=environment,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    code, *names = completed.stdout.splitlines()
    return int(code), set(" ".join(names).split())


def test_the_probe_sees_a_solver_when_one_is_imported(tmp_path: Path) -> None:
    """The check itself can fail: ``analyse`` runs a Clarabel check and loads cvxpy."""
    argv = ["analyse", "puma560", "--q=0,33,-24,0,87,0", "--deg"]
    code, loaded = _loaded_after(argv, tmp_path)
    assert code == 0 and {"cvxpy", "pydantic"} <= loaded


@pytest.mark.parametrize(
    "argv",
    [
        ["--help"],
        ["validate", str(REPO / "studies" / "ci_smoke.yaml")],
        ["validate", "puma560"],
        ["validate", str(REPO / "configs" / "catalogues" / "strain_wave_actuators.csv")],
    ],
)
def test_help_and_validate_import_no_solver(argv: list[str], tmp_path: Path) -> None:
    code, loaded = _loaded_after(argv, tmp_path)
    assert code == 0
    assert not loaded & set(SOLVERS)


def test_help_imports_neither_the_schemas_nor_the_dynamics(tmp_path: Path) -> None:
    """``--help`` needs the commands' options only: no pydantic, CasADi, matplotlib, pandas."""
    code, loaded = _loaded_after(["--help"], tmp_path)
    assert code == 0
    assert not loaded


def test_a_study_without_sizing_or_plots_imports_no_solver(tmp_path: Path) -> None:
    study = yaml.safe_load((REPO / "studies" / "ci_smoke.yaml").read_text())
    study["output"] = {"plots": False}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    code, loaded = _loaded_after(["run", str(path), "--out", str(tmp_path / "out")], tmp_path)
    assert code == 0 and (tmp_path / "out" / "isotropy.csv").exists()
    assert not loaded & set(SOLVERS)


def test_a_command_imports_only_its_own_module(tmp_path: Path) -> None:
    """``run`` and ``validate`` register themselves alone; ``--help`` lists every command."""
    modules = tuple(f"isodesign.cli.{name}_command" for name in ("analyse", "run", "validate"))
    study = yaml.safe_load((REPO / "studies" / "ci_smoke.yaml").read_text())
    study["output"] = {"plots": False}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    run = ["run", str(path), "--out", str(tmp_path / "out"), "--force"]
    assert _loaded_after(run, tmp_path, modules) == (0, {modules[1]})
    assert _loaded_after(["validate", str(path)], tmp_path, modules) == (0, {modules[2]})
    assert _loaded_after(["--help"], tmp_path, modules) == (0, set(modules))


def test_commands_registered_one_at_a_time_all_work_in_one_process(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from isodesign.cli.app import main

    assert main(["run", "no-such-study.yaml"]) == 2
    assert main(["validate", "puma560"]) == 0
    assert main(["analyse", "--help"]) == 0
    assert main(["--help"]) == 0
    listed = capsys.readouterr().out.split("Commands:")[1].split()
    assert [word for word in listed if word in ("analyse", "run", "validate")] == [
        "analyse",
        "run",
        "validate",
    ]


def test_a_study_of_a_compiled_robot_imports_no_casadi(tmp_path: Path) -> None:
    study = yaml.safe_load((REPO / "studies" / "ci_smoke.yaml").read_text())
    study["output"] = {"plots": False}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    argv = ["run", str(path), "--out", str(tmp_path / "out"), "--force"]
    _loaded_after(argv, tmp_path)  # compiles the dynamics if they are not cached yet
    code, loaded = _loaded_after(argv, tmp_path)
    assert code == 0 and "casadi" not in loaded and "pydantic" in loaded


def test_commands_keep_openblas_to_one_thread_unless_told(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The runs parallelise themselves; a user's own setting stands."""
    from isodesign.cli.app import main

    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    assert main(["--help"]) == 0
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "3")
    assert main(["--help"]) == 0
    assert os.environ["OPENBLAS_NUM_THREADS"] == "3"
    capsys.readouterr()
