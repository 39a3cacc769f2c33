"""The duty-cycle figures of a study: ``plots/duty_<cycle>_<variant>.png``, one per cycle and
variant (:mod:`isodesign.plots.duty_figure`), drawn after the cycles are evaluated."""

from __future__ import annotations

from pathlib import Path

from isodesign.study.duty_cycles.evaluation import StudyDuty
from isodesign.study.study_file_reader import Study


def duty_plot_path(directory: Path, cycle: str, variant: str) -> Path:
    """Where the figure of ``cycle`` on ``variant`` goes."""
    return directory / f"duty_{cycle}_{variant}.png"


def write_duty_plots(study: Study, duty: StudyDuty, directory: Path) -> list[Path]:
    """Every cycle's figure on every variant, in the order of ``duty.cycles``."""
    from isodesign.plots.duty_figure import plot_duty_cycle

    prismatic = study.robot.prismatic.tolist()
    drawn = []
    for item in duty.cycles:
        cycle = item.result.statistics.cycle
        drawn.append(
            plot_duty_cycle(
                item.result,
                item.drives,
                prismatic,
                duty_plot_path(directory, cycle, item.variant),
                f"{study.name}: duty cycle {cycle} on {item.variant}",
            )
        )
    return drawn
