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

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "Study": "study_file_reader",
    "load_study": "study_file_reader",
    "StudyResult": "study_result",
    "run_study": "runner",
    "RequirementReport": "requirements_gate",
    "check_requirements": "requirements_gate",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
