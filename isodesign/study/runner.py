"""Run a validated study: chunks on a backend, streamed tables, plots, report, manifest.

The order of work keeps bad input and interruptions harmless: the study is validated
(:func:`~isodesign.study.study_file_reader.load_study`) and the sizing solved before the output directory
is touched; chunk results are stored atomically as they finish; the final tables are merged
from the chunks into temporary files and renamed.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from isodesign.analysis.columns import AB_CURVE_COLUMNS, isotropy_columns
from isodesign.analysis.status import STATUSES
from isodesign.atomic import atomic_write_text
from isodesign.description.robot import RobotDescription
from isodesign.errors import ConfigError
from isodesign.plots.process import PlotWorker
from isodesign.study.backends import (
    DEFAULT_BACKEND,
    Backend,
    check_backend_options,
    make_backend,
)
from isodesign.study.chunk_loads import WRENCH_CURVE_HEADER, actuator_labels, row_labels
from isodesign.study.chunks import ChunkTask, DesignTask, face_labels, run_chunk
from isodesign.study.duty_cycles.gate import duty_verdicts
from isodesign.study.outputs.chunk_summaries import Summary, joined
from isodesign.study.outputs.manifest import write_manifest
from isodesign.study.outputs.output_folder import claim_output_folder, remove_stale
from isodesign.study.outputs.plot_plans import curves_not_drawn, plot_plans
from isodesign.study.outputs.report import headline_rows, write_report
from isodesign.study.outputs.tables import ChunkStore, merge_table
from isodesign.study.requirements_gate import GateLabels, RequirementReport, check_requirements
from isodesign.study.study_file_reader import Study, result_variant
from isodesign.study.study_file_schema import Levels
from isodesign.study.study_result import StudyResult

if TYPE_CHECKING:
    from isodesign.sizing.outcome.result import SizingResult
    from isodesign.study.duty_cycles.evaluation import StudyDuty

ProgressCallback = Callable[[int, int], None]
"""Called with (chunks done, chunks in total) after every chunk."""


def _design(robot: RobotDescription, variants: list[tuple[str, np.ndarray]]) -> DesignTask:
    lower, upper = robot.torque_lower, robot.torque_upper
    return DesignTask(
        robot=robot.to_dict(),
        fingerprint=f"{robot.fingerprint()}:{robot.task}",
        variants=tuple(
            (name, tuple((lower * s).tolist()), tuple((upper * s).tolist())) for name, s in variants
        ),
    )


def _designs(study: Study) -> list[DesignTask]:
    """One design per distinct robot (tool, payload) and task, with the variants analysed on it."""
    groups: dict[str, tuple[RobotDescription, list[tuple[str, np.ndarray]]]] = {}
    for name, scale in study.variants:
        robot = study.variant_robot(name)
        key = f"{robot.fingerprint()}:{robot.task}"
        groups.setdefault(key, (robot, []))[1].append((name, scale))
    return [_design(robot, variants) for robot, variants in groups.values()]


def _size(study: Study) -> SizingResult | None:
    if study.spec.sizing is None:
        return None
    from isodesign.sizing.run import size_design
    from isodesign.study.duty_cycles.reading import sizing_duty_cycles

    block = study.configurations.block(0, study.configurations.count)
    if not block.in_limits.any():
        raise ConfigError(
            f"none of the {block.q.shape[0]} configurations is within the joint limits: nothing"
            " to size ('isodesign analyse' at one of them names the joint outside its limits)",
            file=study.path,
            key="configurations",
        )
    return size_design(
        study.spec.sizing,
        study.robot,
        block.q[block.in_limits],
        study.path.parent,
        weights=study.weights,
        config_ids=np.flatnonzero(block.in_limits),
        variant_robots={name: study.variant_robot(name) for name in study.variant_names},
        cycles=sizing_duty_cycles(study.spec, study.duty_cycles),
    )


def _why_absent(study: Study, sizing: SizingResult | None) -> dict[str, str]:
    """The sizing's result variant when the sizing found no design, with its status and reason."""
    if sizing is None or sizing.robot is not None:
        return {}
    message = getattr(sizing, "message", "")
    why = f"sizing {sizing.status}: {message}" if message else f"sizing {sizing.status}"
    return {result_variant(study.spec.sizing): why}


def plan_tasks(study: Study, designs: tuple[DesignTask, ...]) -> list[ChunkTask]:
    """Every chunk of the study, in config_id order."""
    size = study.spec.output.chunk_size
    count = study.configurations.count
    tasks = []
    for index, start in enumerate(range(0, count, size)):
        stop = min(start + size, count)
        tasks.append(
            ChunkTask(
                index=index,
                start=start,
                stop=stop,
                configurations=study.configurations.block_spec(start, stop),
                designs=designs,
                weights=tuple(study.weights.tolist()),
                ab_curve="ab_curve" in study.spec.analyses,
                ab_curve_limit=study.spec.output.ab_curve_limit,
                float_format=study.spec.output.float_format,
                wrench_curve="wrench_curve" in study.spec.analyses,
                payload_levels=_levels(study.spec.max_payload)
                if "max_payload" in study.spec.analyses
                else None,
                together=_together(study),
            )
        )
    return tasks


def _levels(levels: Levels | None) -> tuple[float, ...]:
    """The levels of a block in the order of the requirement rows' levels (0 when absent)."""
    from isodesign.analysis.loads.requirement_rows import LEVELS

    return tuple(0.0 if levels is None else float(getattr(levels, name)) for name in LEVELS)


def _together(study: Study) -> tuple[float, ...] | None:
    """The combined requirement's levels, None when the study states none."""
    requirements = study.spec.requirements
    if requirements is None or requirements.together is None:
        return None
    return _levels(requirements.together)


def _run_chunks(
    runner: Backend,
    store: ChunkStore,
    tasks: list[ChunkTask],
    finished: set[int],
    progress: ProgressCallback | None,
    after_chunk: Callable[[int], None] | None,
) -> tuple[int, float, dict[int, Summary]]:
    """Compute and store the chunks not yet finished; (chunks resumed, summed compute [s],
    the summaries of the chunks computed, by chunk)."""
    todo = [t for t in tasks if t.index not in finished]
    done = resumed = len(tasks) - len(todo)
    compute = 0.0
    computed: dict[int, Summary] = {}
    if progress is not None:
        progress(done, len(tasks))
    for result in runner.map_unordered(run_chunk, todo):
        store.write(result)
        computed[result.index] = result.summary
        compute += result.seconds
        done += 1
        if progress is not None:
            progress(done, len(tasks))
        if after_chunk is not None:
            after_chunk(result.index)
    return resumed, compute, computed


def _summaries(
    store: ChunkStore, indices: list[int], variants: list[str], computed: dict[int, Summary]
) -> Summary:
    """Per variant, its summary columns over the chunks ``indices`` in order: those computed
    by this run as they came back, the resumed ones from their files."""
    stored = {index: store.summary(index, variants) for index in indices if index not in computed}
    return joined({**stored, **computed}, indices, variants)


def _merge_tables(
    study: Study, store: ChunkStore, variants: list[str], indices: list[int], out: Path
) -> dict[str, Path]:
    files = {"isotropy": out / "isotropy.csv"}
    header = isotropy_columns(
        study.robot.dof,
        study.robot.prismatic.tolist(),
        study.configurations.columns,
        payload="max_payload" in study.spec.analyses,
    )
    merge_table(files["isotropy"], header, store, "iso", variants, indices)
    if "ab_curve" in study.spec.analyses:
        files["ab_curve"] = out / "ab_curve.csv"
        merge_table(files["ab_curve"], AB_CURVE_COLUMNS, store, "ab", variants, indices)
    if "wrench_curve" in study.spec.analyses:
        files["wrench_curve"] = out / "wrench_curve.csv"
        merge_table(files["wrench_curve"], WRENCH_CURVE_HEADER, store, "wc", variants, indices)
    return files


def _status_counts(summaries: dict[str, dict[str, Any]]) -> dict[str, dict[str, int]]:
    return {
        name: {s.value: int((columns["status"] == i).sum()) for i, s in enumerate(STATUSES)}
        for name, columns in summaries.items()
    }


def run_study(
    study: Study,
    out_dir: str | Path,
    *,
    backend: str = DEFAULT_BACKEND,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    progress: ProgressCallback | None = None,
    command: list[str] | None = None,
    after_chunk: Callable[[int], None] | None = None,
) -> StudyResult:
    """Run ``study`` and write its outputs into ``out_dir``.

    Args:
        study: The validated study.
        out_dir: Output directory (created).
        backend: ``threads`` (chunks side by side in this process), ``serial`` (one at a
            time), ``process`` or ``dask``.
        workers: Worker count (default: the CPU count).
        scheduler: Dask scheduler address; a LocalCluster is started when absent.
        resume: Keep the chunks of an interrupted run of the same study.
        force: Write into a folder that holds another study's results (replacing them).
        progress: Called after every chunk with (done, total).
        command: The command line, recorded in run.json.
        after_chunk: Called with each stored chunk's index (tests use it to interrupt).

    Returns:
        The :class:`StudyResult`; the caller decides the exit code from ``passed``.
    """
    check_backend_options(backend, workers, scheduler)
    out = Path(out_dir)
    previous = claim_output_folder(study.name, out, force=force)
    began = time.perf_counter()
    sizing = _size(study)
    timings = {"sizing": time.perf_counter() - began}
    designs = _designs_with_sizing(study, sizing)
    # the plots start before the backend (a fork must not copy its threads), drawing later
    plotter = (
        PlotWorker(*plot_plans(study, designs), out / "plots") if study.spec.output.plots else None
    )
    try:
        # a backend that cannot start (an unreachable scheduler) fails before any file is written
        runner = make_backend(backend, workers, scheduler)
        if plotter is not None:
            plotter.begin()
        stage = time.perf_counter()
        store, tasks, (resumed, compute, computed) = _evaluate(
            runner, study, designs, out, resume=resume, progress=progress, after_chunk=after_chunk
        )
        timings.update(evaluate=time.perf_counter() - stage, chunk_compute_summed=compute)
        summaries, files, requirements, duty = _tables_and_verdicts(
            study, store, (designs, tasks, computed), plotter, out, sizing, timings
        )
        plots = _finish_plots(plotter, timings, _duty_plots(study, duty, out, timings))
        files.update(report=out / "report.md", manifest=out / "run.json")
        timings["total"] = time.perf_counter() - began
        result = StudyResult(
            out_dir=out,
            study_hash=study.study_hash,
            files=files,
            plots=tuple(plots),
            requirements=requirements,
            sizing=sizing,
            chunks=len(tasks),
            chunks_resumed=resumed,
            status_counts=_status_counts(summaries),
            timings=timings,
            headline=tuple(headline_rows(summaries, study)),
            curves_not_drawn=tuple(curves_not_drawn(study, summaries) if plotter else ()),
            duty=duty,
        )
        _write_report_and_manifest(study, result, summaries, runner, backend, command)
        store.discard()
        remove_stale(previous, {*files.values(), *plots})
        return result
    finally:
        if plotter is not None:
            plotter.close()


def _tables_and_verdicts(
    study: Study,
    store: ChunkStore,
    work: tuple[list[DesignTask], list[ChunkTask], dict[int, Summary]],
    plotter: PlotWorker | None,
    out: Path,
    sizing: SizingResult | None,
    timings: dict[str, float],
) -> tuple[Summary, dict[str, Path], RequirementReport | None, StudyDuty | None]:
    """Merge the chunk tables (``work``: the designs, chunks and computed summaries), write
    the sizing's files, evaluate the duty cycles and write theirs, and check the requirements."""
    duty = _duty(study, sizing, timings)
    stage = time.perf_counter()
    summaries, files = _merge(study, store, *work, plotter, out)
    timings["merge"] = time.perf_counter() - stage
    files.update(_write_sizing_and_normalised_study(study, sizing, out))
    if duty is not None:
        from isodesign.study.duty_cycles.tables import write_duty_tables

        files.update(write_duty_tables(study, duty, out))
    return summaries, files, _gate(study, summaries, sizing, duty), duty


def _finish_plots(
    plotter: PlotWorker | None, timings: dict[str, float], drawn: list[Path]
) -> list[Path]:
    """Wait for the plot worker; its wait is the plot stage the user sees. ``drawn``: the
    plots drawn meanwhile (the duty cycles', while the worker draws), listed after its own."""
    stage = time.perf_counter()
    plots = plotter.finish() if plotter is not None else []
    timings["plots"] = time.perf_counter() - stage
    return plots + drawn


def _duty_plots(
    study: Study, duty: StudyDuty | None, out: Path, timings: dict[str, float]
) -> list[Path]:
    """The duty-cycle figures, if the study draws plots and has cycles (``timings`` gets
    ``duty_cycles_plots``)."""
    if duty is None or not duty.cycles or not study.spec.output.plots:
        return []
    stage = time.perf_counter()
    from isodesign.study.duty_cycles.figures import write_duty_plots

    drawn = write_duty_plots(study, duty, out / "plots")
    timings["duty_cycles_plots"] = time.perf_counter() - stage
    return drawn


def _designs_with_sizing(study: Study, sizing: SizingResult | None) -> list[DesignTask]:
    """The study's designs (:func:`_designs`), and the sized design as its result variant when
    the sizing found one."""
    designs = _designs(study)
    if sizing is not None and sizing.robot is not None:
        variant = result_variant(study.spec.sizing)
        designs.append(_design(sizing.robot, [(variant, np.ones(study.robot.dof))]))
    return designs


def _run_key(study: Study, designs: list[DesignTask]) -> str:
    """What the stored chunks of a run belong to: the study and the designs analysed."""
    return hashlib.sha256(
        (study.study_hash + "".join(d.fingerprint for d in designs)).encode()
    ).hexdigest()[:16]


def _evaluate(
    runner: Backend,
    study: Study,
    designs: list[DesignTask],
    out: Path,
    *,
    resume: bool,
    progress: ProgressCallback | None,
    after_chunk: Callable[[int], None] | None,
) -> tuple[ChunkStore, list[ChunkTask], tuple[int, float, dict[int, Summary]]]:
    """Every chunk of the study computed (or resumed) on ``runner`` into the store in ``out``,
    which is closed after: the store, the chunks and what :func:`_run_chunks` returns."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        store = ChunkStore(out, _run_key(study, designs))
        tasks = plan_tasks(study, tuple(designs))
        return (
            store,
            tasks,
            _run_chunks(runner, store, tasks, store.prepare(resume=resume), progress, after_chunk),
        )
    finally:
        runner.close()


def _merge(
    study: Study,
    store: ChunkStore,
    designs: list[DesignTask],
    tasks: list[ChunkTask],
    computed: dict[int, Summary],
    plotter: PlotWorker | None,
    out: Path,
) -> tuple[Summary, dict[str, Path]]:
    """The sweep's summaries, handed to ``plotter`` to draw while the chunks' tables are merged
    into the final ones: the summaries and the tables written."""
    variants = sorted(name for d in designs for name, _, _ in d.variants)
    indices = [t.index for t in tasks]
    summaries = _summaries(store, indices, variants, computed)
    if plotter is not None:
        plotter.draw(summaries)
    return summaries, _merge_tables(study, store, variants, indices, out)


def _duty(study: Study, sizing: SizingResult | None, timings: dict[str, float]) -> StudyDuty | None:
    """The study's duty cycles (and holding torques) on every variant, the sizing's result
    variant included; None if the study has neither. ``timings`` gets the time the cycles took
    to read (when the study was loaded) and to evaluate."""
    requirements = study.spec.requirements
    if not study.duty_cycles and not (requirements is not None and requirements.holding):
        return None
    began = time.perf_counter()
    from isodesign.study.duty_cycles.evaluation import evaluate_study_duty

    variants = [(name, study.variant_robot(name), scale) for name, scale in study.variants]
    if sizing is not None and sizing.robot is not None:
        variants.append((result_variant(study.spec.sizing), sizing.robot, np.ones(study.robot.dof)))
    duty = evaluate_study_duty(study, variants)
    timings.update(
        duty_cycles_read=study.duty_read_seconds,
        duty_cycles_evaluate=time.perf_counter() - began,
    )
    return duty


def _gate(
    study: Study, summaries: Summary, sizing: SizingResult | None, duty: StudyDuty | None
) -> RequirementReport | None:
    """The requirements' verdicts, if the study states requirements."""
    requirements = study.spec.requirements
    if requirements is None:
        return None
    labels = {
        name: GateLabels(
            face_labels(study.variant_robot(name)),
            actuator_labels(study.variant_robot(name)),
            row_labels(study.variant_robot(name)),
        )
        for name in summaries
    }
    report = check_requirements(requirements, summaries, _why_absent(study, sizing), labels)
    if duty is None:
        return report
    return replace(
        report, duty=duty_verdicts(requirements, duty, list(requirements.variants or summaries))
    )


def _write_sizing_and_normalised_study(
    study: Study, sizing: SizingResult | None, out: Path
) -> dict[str, Path]:
    """The sizing's tables, if the study has a sizing, and study.normalised.yaml (the study as
    validated, every default filled in), by role."""
    files: dict[str, Path] = {}
    if sizing is not None:
        from isodesign.sizing.outcome.sizing_table import write_sizing_tables

        files.update(write_sizing_tables(sizing, out))
    files["normalised_study"] = out / "study.normalised.yaml"
    atomic_write_text(files["normalised_study"], yaml.safe_dump(study.normalised, sort_keys=True))
    return files


def _write_report_and_manifest(
    study: Study,
    result: StudyResult,
    summaries: Summary,
    runner: Backend,
    backend: str,
    command: list[str] | None,
) -> None:
    """report.md and run.json, the backend's workers and scheduler recorded."""
    write_report(result.files["report"], study, result, summaries)
    write_manifest(
        result.files["manifest"],
        study,
        result,
        backend=backend,
        workers=runner.workers,
        scheduler=runner.address,
        command=command,
    )
