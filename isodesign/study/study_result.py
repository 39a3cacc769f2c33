"""The outcome of a study run (:func:`isodesign.study.runner.run_study`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from isodesign.study.requirements_gate import RequirementReport

if TYPE_CHECKING:
    from isodesign.sizing.outcome.result import SizingResult
    from isodesign.study.duty_cycles.evaluation import StudyDuty


@dataclass(frozen=True)
class StudyResult:
    """The outcome of :func:`run_study`.

    Attributes:
        out_dir: The output directory.
        study_hash: Hash of the normalised study.
        files: Output files by role (``isotropy``, ``ab_curve``, ``report``, ``manifest`` ...).
        plots: PNG files written.
        requirements: The gate's verdicts, if the study states requirements.
        sizing: The sizing result, if the study has a sizing block.
        chunks: Chunks in the run.
        chunks_resumed: Chunks taken from a previous, interrupted run.
        status_counts: Per variant, rows per status.
        timings: Wall times [s] of the stages.
        headline: Per variant and quantity, min/median/max and the worst configuration
            (:func:`isodesign.study.outputs.report.headline_rows`).
        curves_not_drawn: config_ids chosen for curve figures that no variant analyses.
        duty: The duty cycles evaluated on every variant, if the study has any (or a
            holding requirement).
    """

    out_dir: Path
    study_hash: str
    files: dict[str, Path]
    plots: tuple[Path, ...]
    requirements: RequirementReport | None
    sizing: SizingResult | None
    chunks: int
    chunks_resumed: int
    status_counts: dict[str, dict[str, int]]
    timings: dict[str, float] = field(default_factory=dict)
    headline: tuple[dict[str, Any], ...] = ()
    curves_not_drawn: tuple[int, ...] = ()
    duty: StudyDuty | None = None

    @property
    def passed(self) -> bool:
        """True unless a requirement is violated or the sizing found no design."""
        sizing_ok = self.sizing is None or self.sizing.robot is not None
        return sizing_ok and (self.requirements is None or self.requirements.passed)
