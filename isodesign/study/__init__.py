"""Study layer: YAML study files, the chunked runner and its backends, tables, report, gate.

Typical use::

    from isodesign.study import load_study, run_study

    study = load_study("studies/ci_smoke.yaml")
    result = run_study(study, "results/ci_smoke", backend="process", workers=2)
    assert result.passed

Names are imported lazily so that worker processes, which need only
:mod:`isodesign.study.chunks`, do not import the schema and its dependencies.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_EXPORTS = {
    "Study": "isodesign.study.loader",
    "load_study": "isodesign.study.loader",
    "StudyResult": "isodesign.study.runner",
    "run_study": "isodesign.study.runner",
    "RequirementReport": "isodesign.study.requirements",
    "check_requirements": "isodesign.study.requirements",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
