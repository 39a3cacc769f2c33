"""Whose results an output folder holds, and the files a new run leaves stale.

A study's run lists everything it wrote in ``run.json`` (``outputs`` and ``plots``). Before a
run, the folder's ``run.json`` says whether it holds another study's results: those are not
mixed with this study's unless asked (``force``). After the run, every file the previous run
listed and this one did not write (a ``sizing.csv`` after the sizing block was removed, the
plots of configurations no longer swept) is removed, so the folder holds one run's results.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from isodesign.errors import ConfigError

MANIFEST = "run.json"


@dataclass(frozen=True)
class PreviousRun:
    """What the folder's ``run.json`` says about the run that wrote it.

    Attributes:
        study: Name of the study it ran.
        files: The files it wrote (outputs and plots), inside the folder.
    """

    study: str
    files: tuple[Path, ...]


def previous_run(out_dir: Path) -> PreviousRun | None:
    """The run recorded in ``out_dir/run.json``, or None if there is none.

    Raises:
        ConfigError: ``run.json`` exists but is not a run record (a foreign folder).
    """
    path = out_dir / MANIFEST
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
        name = str(data["study"]["name"])
        listed = [*data.get("outputs", {}).values(), *data.get("plots", [])]
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        raise ConfigError(
            "run.json there is not an isodesign run record; choose another --out",
            file=out_dir,
        ) from None
    root = out_dir.resolve()
    files = tuple(
        out_dir / entry
        for entry in listed
        if isinstance(entry, str) and (out_dir / entry).resolve().is_relative_to(root)
    )
    return PreviousRun(name, files)


def claim_output_folder(study_name: str, out_dir: Path, *, force: bool) -> PreviousRun | None:
    """Check that ``out_dir`` may receive ``study_name``'s results; the run it holds, if any.

    Raises:
        ConfigError: It holds another study's results and ``force`` is not set.
    """
    previous = previous_run(out_dir)
    if previous is not None and previous.study != study_name and not force:
        raise ConfigError(
            f"holds the results of study {previous.study!r}, not {study_name!r}: "
            "choose another --out, or pass --force to replace them",
            file=out_dir,
        )
    return previous


def remove_stale(previous: PreviousRun | None, written: set[Path]) -> list[Path]:
    """Delete the files of the previous run that this run did not write; the ones deleted."""
    if previous is None:
        return []
    kept = {path.resolve() for path in written}
    removed = []
    for path in previous.files:
        if path.resolve() not in kept and path.is_file():
            path.unlink()
            removed.append(path)
    return removed
