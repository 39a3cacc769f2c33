"""run.json: what ran, with which software, on what, and how long it took."""

from __future__ import annotations

import json
import platform
import sys
from importlib.metadata import PackageNotFoundError
from pathlib import Path
from typing import TYPE_CHECKING, Any

from isodesign.atomic import atomic_write_text
from isodesign.study.study_file_reader import Study
from isodesign.versions import installed_version

if TYPE_CHECKING:
    from isodesign.study.study_result import StudyResult

PACKAGES = (
    "isodesign",
    "numpy",
    "casadi",
    "pin",
    "cvxpy",
    "clarabel",
    "pandas",
    "pydantic",
    "pyyaml",
    "matplotlib",
    "dask",
    "distributed",
)


def versions() -> dict[str, str | None]:
    """Installed versions of isodesign and its dependencies (``None`` if absent)."""
    found: dict[str, str | None] = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            found[name] = installed_version(name)
        except PackageNotFoundError:
            found[name] = None
    return found


def manifest_data(
    study: Study,
    result: StudyResult,
    *,
    backend: str,
    workers: int,
    scheduler: str | None,
    command: list[str] | None,
) -> dict[str, Any]:
    """The contents of run.json as plain data."""
    out = result.out_dir
    data: dict[str, Any] = {
        "study": {
            "name": study.name,
            "file": str(study.path.resolve()),
            "hash": study.study_hash,
            "normalised_copy": "study.normalised.yaml",
        },
        "robot": {
            "name": study.robot.name,
            "source": None if study.robot.source is None else str(study.robot.source),
            "fingerprint": study.robot.fingerprint(),
        },
        "command": list(sys.argv) if command is None else list(command),
        "versions": versions(),
        "platform": {"system": platform.system(), "machine": platform.machine()},
        "backend": backend,
        "workers": workers,
        "scheduler": scheduler,
        "configurations": study.configurations.count,
        "variants": [name for name in result.status_counts],
        "chunks": result.chunks,
        "chunks_resumed": result.chunks_resumed,
        "chunk_size": study.spec.output.chunk_size,
        "status_counts": result.status_counts,
        "timings_s": {k: round(v, 6) for k, v in result.timings.items()},
        "outputs": {k: str(p.relative_to(out)) for k, p in result.files.items()},
        "plots": [str(p.relative_to(out)) for p in result.plots],
        "passed": result.passed,
    }
    if result.requirements is not None:
        data["requirements"] = [
            {
                "requirement": v.text,
                "passed": v.passed,
                "checked": v.checked,
                "violated": v.violated,
                "worst_value": None if v.extreme != v.extreme else v.extreme,
            }
            for v in result.requirements.verdicts
        ] + [{"requirement": v.text, "passed": v.passed} for v in result.requirements.duty]
    if result.sizing is not None:
        data["sizing"] = {"status": result.sizing.status, **result.sizing.manifest}
    return data


def write_manifest(path: str | Path, study: Study, result: StudyResult, **options: Any) -> None:
    """Write run.json atomically (see :func:`manifest_data` for the options)."""
    data = manifest_data(study, result, **options)
    atomic_write_text(path, json.dumps(data, indent=2, default=str) + "\n")
