"""``isodesign run STUDY.yaml``: run a study and gate on its requirements.

Exit codes: 0 success, 1 a stated requirement is violated (the worst violations are printed)
or the sizing found no design, 2 bad input (raised as ConfigError; nothing is written).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from isodesign.cli.notices import warning_line
from isodesign.cli.wording import counted
from isodesign.errors import ConfigError
from isodesign.study.backends import DEFAULT_BACKEND, check_backend_options

if TYPE_CHECKING:  # the study modules import the schemas (pydantic): not for --help
    from rich.progress import Progress

    from isodesign.study.runner import ProgressCallback
    from isodesign.study.study_file_reader import Study
    from isodesign.study.study_result import StudyResult

EXIT_REQUIREMENT_VIOLATED = 1


def _print_warnings(caught: list[warnings.WarningMessage]) -> None:
    for warning in caught:
        print(warning_line(warning), file=sys.stderr)


def output_directory(study: Study, out: Path | None) -> Path:
    """``--out``, else the study's ``output.dir``, else ``results/<name>``."""
    if out is not None:
        target = out
    elif study.spec.output.dir is not None:
        target = Path(study.spec.output.dir)
    else:
        target = Path("results") / study.name
    if target.exists() and not target.is_dir():
        raise ConfigError(f"{target} exists and is not a directory", key="--out")
    parent = target.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ConfigError(f"{parent} is a file, so {target} cannot be created", key="--out")
    return target


def _violations(study: Study, result: StudyResult) -> list[str]:
    lines = []
    if result.sizing is not None and result.sizing.robot is None:
        from isodesign.sizing.outcome.summary_text import reasons

        lines += reasons(result.sizing)
    if result.requirements is not None:
        from isodesign.study.requirements_gate import format_violations
        from isodesign.study.study_file_reader import study_configuration_text

        lines += format_violations(result.requirements, study_configuration_text(study))
    return lines


HEADLINE_UNITS = {
    "a_iso": "m/s^2",
    "b_iso": "rad/s^2",
    "e_max": "-",
    "f_iso": "N",
    "m_iso": "N*m",
    "max_payload": "kg",
}
"""The headline's quantities in the terminal summary, in order, with their units."""


def headline_table(result: StudyResult) -> str:
    """Worst (smallest) a_iso, b_iso and e_max per variant, with the limiting joint and where,
    then the force and moment held and the largest payload (when the study has them)."""
    cells: dict[str, dict[str, str]] = {}
    for row in result.headline:
        text = "n/a"
        if row["count"]:
            text = f"{row['min']:.4g} (j{row['worst_joint']} @ {row['worst_config']})"
        cells.setdefault(row["variant"], {})[row["metric"]] = text
    shown = [m for m in HEADLINE_UNITS if any(m in c for c in cells.values())]
    header = ("variant", *(f"{m} [{HEADLINE_UNITS[m]}]" for m in shown))
    body = [(v, *(c.get(m, "") for m in shown)) for v, c in cells.items()]
    widths = [max(len(r[i]) for r in (header, *body)) for i in range(len(header))]
    lines = [
        "  ".join(text.ljust(w) for text, w in zip(r, widths, strict=True)).rstrip()
        for r in (header, *body)
    ]
    return "worst over the configurations (limiting joint @ config_id):\n  " + "\n  ".join(lines)


NOT_ANALYSED = {
    "out_of_limits": "outside the robot file's joint limits (not analysed)",
    "singular": "singular (values left empty)",
    "gravity_overload": "where gravity alone exceeds a torque bound (a = b = e_max = 0)",
}
"""The statuses the terminal summary counts, and what each means."""


def status_lines(status_counts: dict[str, dict[str, int]], configurations: int) -> list[str]:
    """How many configurations were outside the limits, singular or overloaded (one line per
    status that occurs; per variant when the variants differ)."""
    lines = []
    for status, meaning in NOT_ANALYSED.items():
        counts = {variant: c.get(status, 0) for variant, c in status_counts.items()}
        if not any(counts.values()):
            continue
        if len(set(counts.values())) == 1:
            lines.append(
                f"{next(iter(counts.values()))} of {configurations} configurations {meaning}"
            )
        else:
            each = ", ".join(f"{variant} {n}" for variant, n in counts.items())
            lines.append(f"configurations {meaning}: {each} of {configurations}")
    return lines


SHOWN_ROWS = 12
"""Studies with at most this many rows per variant print every row, larger ones the worst."""


def rows_table(isotropy_csv: Path) -> str:
    """Every row of a small isotropy.csv: a, b, e_max with their limiting joints, kappas."""
    import pandas as pd

    table = pd.read_csv(isotropy_csv, keep_default_na=False, dtype=str)
    columns = {
        "variant": "variant",
        "config_id": "config",
        "a_iso [m/s^2]": "a_iso [m/s^2]",
        "a_limit_joint": "j",
        "b_iso [rad/s^2]": "b_iso [rad/s^2]",
        "b_limit_joint": "j ",
        "e_max [-]": "e_max [-]",
        "e_limit_joint": " j",
        "kappa_Ev [-]": "kappa_Ev",
        "kappa_Ew [-]": "kappa_Ew",
        "status": "status",
    }
    shown = table[list(columns)].rename(columns=columns)
    for name in ("a_iso [m/s^2]", "b_iso [rad/s^2]", "e_max [-]", "kappa_Ev", "kappa_Ew"):
        shown[name] = [f"{float(v):.4g}" if v else "" for v in shown[name]]
    return shown.to_string(index=False)


def _progress_bar(quiet: bool) -> tuple[Progress | None, ProgressCallback | None]:
    """A rich progress bar on stderr when it is a terminal, else nothing."""
    if quiet or not sys.stderr.isatty():
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    bar = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    task = bar.add_task("chunks", total=None)

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    return bar, update


def run(
    study: Annotated[Path, typer.Argument(help="The study file (YAML).")],
    out: Annotated[
        Path | None, typer.Option("--out", help="Output directory (default: results/NAME).")
    ] = None,
    backend: Annotated[
        str,
        typer.Option(
            "--backend",
            help="threads (chunks side by side in this process), serial (one at a time), "
            "process or dask.",
        ),
    ] = DEFAULT_BACKEND,
    workers: Annotated[
        int | None, typer.Option("--workers", help="Worker count (default: the CPU count).")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler", help="Dask scheduler address; a LocalCluster is started without it."
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue from the chunks of an interrupted run.")
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress bar and no summary.")] = False,
    force: Annotated[
        bool,
        typer.Option("--force", help="Write into a folder that holds another study's results."),
    ] = False,
) -> None:
    """Run a study: isotropy.csv, ab_curve.csv, plots, report.md and run.json in the output directory."""
    from isodesign.study.study_file_reader import load_study

    check_backend_options(backend, workers, scheduler)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        loaded = load_study(study)
    if not quiet:
        _print_warnings(caught)
    target = output_directory(loaded, out)
    options = {"backend": backend, "workers": workers, "scheduler": scheduler}
    result = _run_with_progress(loaded, target, quiet, resume=resume, force=force, **options)
    if not quiet:
        _print_summary(loaded, result, target)
    if not result.passed:
        for line in _violations(loaded, result):
            print(line, file=sys.stderr)
        raise typer.Exit(EXIT_REQUIREMENT_VIOLATED)


def _run_with_progress(loaded: Study, target: Path, quiet: bool, **options: Any) -> StudyResult:
    """Run the study into ``target`` with the plot process it needs (none without plots) and a
    progress bar unless ``quiet``; ``options`` go to :func:`~isodesign.study.runner.run_study`."""
    from isodesign.plots import process as plot_process
    from isodesign.study.runner import run_study

    if loaded.spec.output.plots:  # before the progress bar's thread starts
        plot_process.prestart()
    else:
        plot_process.discard()
    bar, update = _progress_bar(quiet)
    if bar is not None:
        bar.start()
    try:
        return run_study(loaded, target, progress=update, command=list(sys.argv), **options)
    finally:
        plot_process.discard()
        if bar is not None:
            bar.stop()


def _print_summary(loaded: Study, result: StudyResult, target: Path) -> None:
    """What the run did, its rows or headline, the statuses, and the sizing and requirements."""
    resumed = f" ({result.chunks_resumed} resumed)" if result.chunks_resumed else ""
    print(
        f"{loaded.name}: {counted(loaded.configurations.count, 'configuration')} x "
        f"{counted(len(result.status_counts), 'variant')} in "
        f"{counted(result.chunks, 'chunk')}{resumed}, "
        f"{result.timings['total']:.2f} s -> {target}"
    )
    if loaded.configurations.count <= SHOWN_ROWS:
        print(rows_table(result.files["isotropy"]))
    else:
        print(headline_table(result))
    for line in status_lines(result.status_counts, loaded.configurations.count):
        print(line)
    if result.curves_not_drawn:
        from isodesign.study.outputs.report import curves_note

        print(curves_note(result.curves_not_drawn))
    _print_sizing(result)
    from isodesign.study.outputs.plausibility import plausibility_warnings

    for line in plausibility_warnings(loaded, result):
        print(f"warning: {line}", file=sys.stderr)
    if result.requirements is not None and result.requirements.passed:
        verdicts = [*result.requirements.verdicts, *result.requirements.duty]
        print("requirements: " + "; ".join(f"{v.text} pass" for v in verdicts))


def _print_sizing(result: StudyResult) -> None:
    """The drives a catalogue selection chose, and the sizing's own lines (warnings to stderr)."""
    sizing = result.sizing
    if sizing is None:
        return
    if "bom" in getattr(sizing, "tables", {}):
        from isodesign.sizing.catalogue.bom import bom_text

        print("selected drives (bom.csv):")
        print(bom_text(sizing.tables["bom"], sizing.manifest))
    from isodesign.sizing.outcome.summary_text import terminal_lines

    for line in terminal_lines(sizing):
        print(line, file=sys.stderr if line.startswith("warning:") else sys.stdout)
