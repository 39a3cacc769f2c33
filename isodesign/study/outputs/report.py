"""report.md: what was run, the headline table, the plots and the requirement verdicts."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status, defined_codes
from isodesign.arrays import finite_median
from isodesign.atomic import atomic_write_text
from isodesign.study.chunk_loads import actuator_labels, row_labels
from isodesign.study.chunks import face_labels
from isodesign.study.outputs.plausibility import plausibility_section
from isodesign.study.requirements_gate import UNITS, format_violations
from isodesign.study.study_file_reader import SIZED_VARIANT, Study, study_configuration_text

if TYPE_CHECKING:
    from isodesign.study.study_result import StudyResult

Summaries = Mapping[str, Mapping[str, NDArray[Any]]]
"""Per variant, the sweep's summary columns."""


HEADLINE = (("a_iso", "a_limit_joint"), ("b_iso", "b_limit_joint"), ("e_max", "e_limit_joint"))
LOAD_HEADLINE = (
    ("f_iso", "f_limit_joint"),
    ("m_iso", "m_limit_joint"),
    ("max_payload", "payload_limit_row"),
)
"""The loads of the headline, counted at singular configurations too (the force and moment
are statics); the payload when the study asks for it, with its limiting row's actuators."""


def _number(value: float) -> str:
    return "n/a" if value != value else ("inf" if np.isinf(value) else f"{value:.4g}")


def curves_note(config_ids: tuple[int, ...]) -> str:
    """Why some configurations have no curve figure."""
    names = ", ".join(str(cid) for cid in config_ids)
    return (
        f"No curve figure for config_id {names}: singular, or overloaded by gravity, for every "
        "variant."
    )


def headline_rows(summaries: Summaries, study: Study) -> list[dict[str, Any]]:
    """Per variant and quantity: min, median, max over the analysed configurations and the
    worst one, with the limiting joints there as the tables write them (``2`` or ``1+2``).

    A quantity the variant's task does not have (b_iso of a position-only task) has count 0.
    The loads (:data:`LOAD_HEADLINE`) count every configuration within the joint limits.
    """
    rows = []
    for variant, columns in summaries.items():
        robot = study.variant_robot(variant)
        defined = defined_codes(columns["status"])
        within = columns["status"] != Status.OUT_OF_LIMITS.code
        quantities = [(m, j, defined, face_labels(robot)) for m, j in HEADLINE]
        quantities += [
            (m, j, within, row_labels(robot) if m == "max_payload" else actuator_labels(robot))
            for m, j in LOAD_HEADLINE
            if m in columns
        ]
        for metric, joint, counted, labels in quantities:
            ids = np.flatnonzero(counted & np.isfinite(columns[metric]))
            rows.append(_headline_row(variant, metric, columns, ids, joint, labels))
    return rows


def _headline_row(
    variant: str,
    metric: str,
    columns: Mapping[str, NDArray[Any]],
    ids: NDArray[np.intp],
    joint: str,
    labels: Sequence[str],
) -> dict[str, Any]:
    """One headline row over the configurations ``ids``."""
    values = columns[metric][ids]
    if values.size == 0:
        return {"variant": variant, "metric": metric, "count": 0}
    worst = int(np.argmin(values))
    return {
        "variant": variant,
        "metric": metric,
        "count": int(values.size),
        "min": float(values.min()),
        "median": finite_median(values),
        "max": float(values.max()),
        "worst_config": int(ids[worst]),
        "worst_joint": labels[int(columns[joint][ids[worst]])],
    }


def _overrides(study: Study, name: str) -> str:
    if name not in study.variant_robots:
        return ""
    robot = study.variant_robot(name)
    payload = "" if robot.payload is None else f", payload {robot.payload.mass:g} kg"
    return f" (tool {robot.tool.tolist()} m{payload})"


def render_report(study: Study, result: StudyResult, summaries: Summaries) -> str:
    """The Markdown text of report.md."""
    lines = [f"# Study `{study.name}`", ""]
    if study.spec.description:
        lines += [study.spec.description.strip(), ""]
    lines += _what_was_run(study, result, summaries)
    lines += _headline(study, summaries)
    lines += _requirements(study, result)
    if result.duty is not None:
        from isodesign.study.duty_cycles.report_section import duty_section

        lines += duty_section(result.duty)
    if result.sizing is not None:
        lines += _sizing(result, summaries)
    lines += plausibility_section(study, result)
    lines += _plots(result)
    lines += [
        "",
        "## Files",
        "",
        *(f"- `{p.relative_to(result.out_dir).as_posix()}`" for p in result.files.values()),
        "",
    ]
    return "\n".join(lines)


def _what_was_run(study: Study, result: StudyResult, summaries: Summaries) -> list[str]:
    """The robot, configurations, variants, weights, analyses and rows by status."""
    spec = study.spec
    configurations = study.configurations
    return [
        "## What was run",
        "",
        f"- Robot: {study.robot.name} (`{spec.robot}`), {study.robot.dof} joints, "
        f"tool {study.robot.tool.tolist()} m in the last link frame, gravity {study.robot.gravity.tolist()} m/s^2"
        + (f", payload {study.robot.payload.mass:g} kg" if study.robot.payload is not None else ""),
        f"- Configurations: {configurations.count} ({configurations.kind})"
        + (
            f", grid shape {list(configurations.shape)}" if configurations.shape is not None else ""
        ),
        *(f"- {note}" for note in configurations.notes),
        "- Variants (torque-bound scale factors per joint): "
        + "; ".join(
            f"`{name}` {scale.tolist()}{_overrides(study, name)}" for name, scale in study.variants
        )
        + "".join(
            f"; `{name}` (the sizing result)" for name in ("sized", "selected") if name in summaries
        ),
        f"- Velocity weights W: {study.weights.tolist()}",
        f"- Analyses: {', '.join(spec.analyses)}; study hash `{study.study_hash}`",
        "- Rows by status: "
        + "; ".join(
            f"{v}: " + ", ".join(f"{k} {n}" for k, n in counts.items() if n)
            for v, counts in result.status_counts.items()
        ),
        "",
    ]


def _headline(study: Study, summaries: Summaries) -> list[str]:
    """Per variant and quantity, min, median, max and the worst configuration."""
    lines = [
        "## Headline",
        "",
        "Over the configurations with status ok or gravity_overload (worst = smallest value); "
        "the force and moment held (f_iso, m_iso) and max_payload over every configuration "
        "within the joint limits, singular ones included.",
        "",
        "| variant | quantity | min | median | max | worst config_id | limiting joint there |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in headline_rows(summaries, study):
        label = f"{row['metric']} [{UNITS[row['metric']]}]"
        if row["count"] == 0:
            lines.append(f"| {row['variant']} | {label} | n/a | n/a | n/a | - | - |")
            continue
        lines.append(
            f"| {row['variant']} | {label} | {_number(row['min'])} | {_number(row['median'])} | "
            f"{_number(row['max'])} | {row['worst_config']} | {row['worst_joint']} |"
        )
    return lines


def _requirements(study: Study, result: StudyResult) -> list[str]:
    """The gate's verdicts and the worst violations, or that none were stated."""
    lines = ["", "## Requirements", ""]
    if result.requirements is None:
        return [*lines, "No requirements stated."]
    lines += [
        "| requirement | verdict | checked | violated | worst value |",
        "|---|---|---|---|---|",
    ]
    for v in result.requirements.verdicts:
        verdict = "pass" if v.passed else "**FAIL**"
        if v.absent_variants:
            verdict += f" (no {', '.join(f'`{name}`' for name, _ in v.absent_variants)})"
        lines.append(
            f"| {v.text} | {verdict} | {v.checked} | {v.violated} | {_number(v.extreme)} |"
        )
    if result.requirements.duty:
        from isodesign.study.duty_cycles.report_section import duty_requirement_rows

        lines += duty_requirement_rows(result.requirements.duty)
    failures = format_violations(result.requirements, study_configuration_text(study))
    if failures:
        lines += ["", "```", *failures, "```"]
    return lines


def _sizing(result: StudyResult, summaries: Summaries) -> list[str]:
    """The sizing's outcome, and the drives selected or where the sized design is."""
    from isodesign.sizing.outcome.summary_text import markdown_lines

    lines = ["", "## Sizing", "", *markdown_lines(result.sizing)]
    if result.sizing is not None and "bom" in result.sizing.tables:
        from isodesign.sizing.catalogue.bom import bom_text

        lines += [
            "",
            "The selected drives (`bom.csv`), analysed as variant `selected`:",
            "",
            "```",
            bom_text(result.sizing.tables["bom"], result.sizing.manifest),
            "```",
        ]
    elif "sizing" in result.files and SIZED_VARIANT in summaries:
        lines += [
            "",
            f"The sized design is in `sizing.csv` and analysed as variant `{SIZED_VARIANT}`.",
        ]
    return lines


def _plots(result: StudyResult) -> list[str]:
    """Every plot shown, and a note on the chosen configurations that got no curves."""
    lines = ["", "## Plots", ""]
    if not result.plots:
        lines.append("No plots.")
    if result.curves_not_drawn:
        lines += [curves_note(result.curves_not_drawn), ""]
    for plot in result.plots:
        relative = plot.relative_to(result.out_dir).as_posix()
        lines += [f"![{plot.stem}]({relative})", ""]
    return lines


def write_report(path: str | Path, study: Study, result: StudyResult, summaries: Summaries) -> None:
    """Write report.md atomically."""
    atomic_write_text(path, render_report(study, result, summaries))
