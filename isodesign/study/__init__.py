"""Study layer: YAML study files, the chunked runner and its backends, tables, report, gate.

Package map:

- ``study_file_schema``: the study-file schema (pydantic models that forbid unknown keys).
- ``study_file_reader``: read and fully validate a study file into a frozen ``Study``.
- ``configurations``: the configuration sets (list, grid, random, workspace), block by block.
- ``blocks``: configuration blocks made from plain data, in worker processes.
- ``chunks``: the unit of parallel work: one chunk of configurations in, table rows out.
- ``chunk_loads``: a chunk's loads: wrench capability, largest payload, combined requirement,
  wrench curves.
- ``backends``: where chunks run: threads, processes or a Dask cluster.
- ``runner``: run a validated study: chunks, tables, plots, report, manifest.
- ``requirements_gate``: check a study's stated bounds at every configuration.
- ``load_checks``: check a study's load keys against its variants' tasks.
- ``study_result``: the outcome of a run.
- ``outputs``: what a run writes: CSV tables, run.json, plot plans, report.md.
- ``duty_cycles``: the study's duty cycles: read, evaluated per variant, gated, tabulated.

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
