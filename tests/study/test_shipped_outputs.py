"""Every shipped study writes the same tables as the recorded reference run, byte for byte.

``golden_tables.json`` holds the SHA-256 of each CSV table a shipped study writes. A change
of code that is meant to leave results alone (restructuring, speed) must keep them; a change
that is meant to change results updates the file, and the commit says why. To record anew::

    python tests/study/test_shipped_outputs.py
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import pytest

from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).with_name("golden_tables.json")
QUICK = ("ci_smoke", "paper_puma560", "puma560_plus15", "puma560_paper_points")

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning", "ignore:.*triangle inequality")


def shipped_studies() -> dict[str, Path]:
    files = sorted((ROOT / "studies").glob("*.yaml")) + sorted(
        (ROOT / "studies" / "examples").glob("*.yaml")
    )
    return {path.stem: path for path in files}


def table_hashes(study_file: Path, out: Path) -> dict[str, str]:
    run_study(load_study(study_file), out)
    return {
        table.name: hashlib.sha256(table.read_bytes()).hexdigest()
        for table in sorted(out.glob("*.csv"))
    }


def _cases() -> list[object]:
    return [
        pytest.param(name, marks=() if name in QUICK else pytest.mark.slow)
        for name in sorted(json.loads(GOLDEN.read_text()))
    ]


def test_every_shipped_study_is_recorded() -> None:
    assert set(shipped_studies()) <= set(json.loads(GOLDEN.read_text()))


@pytest.mark.parametrize("name", _cases())
def test_shipped_study_tables_are_unchanged(name: str, tmp_path: Path) -> None:
    expected = json.loads(GOLDEN.read_text())[name]
    assert table_hashes(shipped_studies()[name], tmp_path / name) == expected


if __name__ == "__main__":
    recorded = {}
    with tempfile.TemporaryDirectory() as scratch:
        for name, path in shipped_studies().items():
            recorded[name] = table_hashes(path, Path(scratch) / name)
            print(name, recorded[name], file=sys.stderr)
    GOLDEN.write_text(json.dumps(recorded, indent=2) + "\n")
