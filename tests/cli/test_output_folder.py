"""``isodesign run`` into a folder that holds results: another study's are refused (exit 2,
one line, nothing touched) unless ``--force``; a previous run's stale files are removed."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
import yaml

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REPO = Path(__file__).resolve().parents[2]

LIST = {
    "name": "folder_list",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {
        "kind": "list",
        "units": "deg",
        "values": [[0, 33, -24, 0, 87, 0], [0, -45, 150, 0, 45, 0], [10, -20, 100, 30, -60, 10]],
    },
    "analyses": ["isotropy", "ab_curve"],
}


def _write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _snapshot(folder: Path) -> dict[str, str]:
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def test_another_studys_folder_is_refused_without_force(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(_write(tmp_path / "a.yaml", LIST)), "--out", str(out), "--quiet"]) == 0
    before = _snapshot(out)
    assert "plots/curves_config2.png" in before
    other = _write(tmp_path / "b.yaml", {**LIST, "name": "other_study"})
    capsys.readouterr()
    assert main(["run", str(other), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"error: {out}: holds the results of study 'folder_list', not 'other_study': "
        "choose another --out, or pass --force to replace them\n"
    )
    assert _snapshot(out) == before  # nothing touched

    grid = {
        **LIST,
        "name": "other_study",
        "configurations": {
            "kind": "grid",
            "units": "deg",
            "joints": {"q1": 0, "q2": {"start": -60, "stop": 0, "num": 3},
                       "q3": {"start": 120, "stop": 180, "num": 3}, "q4": 0, "q5": 45, "q6": 0},
        },
    }  # fmt: skip
    assert main(["run", str(_write(other, grid)), "--out", str(out), "--quiet", "--force"]) == 0
    after = _snapshot(out)
    # the other study's curve figures are gone; only this run's files remain
    assert sorted(after) == [
        "ab_curve.csv",
        "isotropy.csv",
        "plots/maps_base.png",
        "report.md",
        "run.json",
        "study.normalised.yaml",
    ]


def test_stale_files_of_the_same_study_are_removed(tmp_path):
    out = tmp_path / "out"
    study = yaml.safe_load((REPO / "studies" / "puma560_plus15.yaml").read_text())
    path = _write(tmp_path / "plus15.yaml", study)
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    assert (out / "sizing.csv").is_file()
    written = set(_snapshot(out))

    study.pop("sizing")  # the designer drops the sizing block and runs again
    assert main(["run", str(_write(path, study)), "--out", str(out), "--quiet"]) == 0
    remaining = set(_snapshot(out))
    assert not (out / "sizing.csv").exists()
    gone = written - remaining
    assert "sizing.csv" in gone and all("sizing" in name for name in gone if "plots" not in name)
    assert {"isotropy.csv", "run.json", "report.md"} <= remaining


def test_a_foreign_run_json_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "run.json").write_text("{not json")
    assert main(["run", str(_write(tmp_path / "a.yaml", LIST)), "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err == (
        f"error: {out}: run.json there is not an isodesign run record; choose another --out\n"
    )
    assert sorted(p.name for p in out.iterdir()) == ["run.json"]
