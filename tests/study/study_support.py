"""Helpers shared by the study tests: write small study files into a temporary folder."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

GRID_STUDY: dict[str, Any] = {
    "name": "small_grid",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "variants": {"base": [1, 1, 1, 1, 1, 1], "plus15": [1, 1.15, 1.15, 1, 1, 1]},
    "configurations": {
        "kind": "grid",
        "units": "deg",
        "joints": {
            "q1": 0,
            "q2": {"start": -90, "stop": 30, "num": 6},
            "q3": {"start": 0, "stop": 180, "num": 7},
            "q4": 0,
            "q5": {"start": -60, "stop": 60, "num": 3},
            "q6": 0,
        },
    },
    "analyses": ["isotropy", "ab_curve"],
    "output": {"chunk_size": 20},
}
"""126 configurations (q5 = 0 rows are singular) in 7 chunks."""

LIST_STUDY: dict[str, Any] = {
    "name": "small_list",
    "robot": "puma560",
    "configurations": {
        "kind": "list",
        "units": "deg",
        "values": [[0, -45, 150, 0, 45, 0], [10, -20, 100, 30, -60, 10], [0, -45, 150, 0, 0, 0]],
    },
    "analyses": ["isotropy", "ab_curve"],
}


def write_study(
    folder: Path, data: dict[str, Any], *, filename: str = "study.yaml", **changes: Any
) -> Path:
    """``data`` updated with ``changes`` (top-level keys; None removes one), written to YAML."""
    content = {**data}
    for key, value in changes.items():
        if value is None:
            content.pop(key, None)
        else:
            content[key] = value
    path = folder / filename
    path.write_text(yaml.safe_dump(content, sort_keys=False))
    return path
