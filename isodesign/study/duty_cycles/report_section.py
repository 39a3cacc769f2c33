"""The duty-cycle section of report.md: per variant and cycle, each joint's loads, the rating
that binds and its verdict; the holding torques; and the gate's duty verdicts as rows of the
requirements table."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from isodesign.study.duty_cycles.gate import DutyVerdict, HoldingVerdict

if TYPE_CHECKING:
    from isodesign.study.duty_cycles.evaluation import HoldingTorque, StudyDuty, VariantCycle

CYCLE_HEADER = (
    "| joint | peak torque [N*m] | RMS torque [N*m] | average torque [N*m] | max speed [rad/s] "
    "| energy [J] | binding rating | utilisation | verdict |"
)


def _g(value: float) -> str:
    return f"{value:.4g}"


def _cycle_table(item: VariantCycle) -> list[str]:
    """One joint per row: the cycle's loads and the binding check."""
    lines = [
        f"Variant `{item.variant}`, cycle `{item.result.statistics.cycle}` "
        f"({item.result.statistics.period:.4g} s):",
        "",
        CYCLE_HEADER,
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for joint, missing in zip(item.result.joints, item.not_rated, strict=True):
        s, binding = joint.statistics, joint.limiting
        failed = [c.criterion for c in joint.checks if not c.passed]
        verdict = "**FAIL** (" + ", ".join(failed) + ")" if failed else "pass"
        if "rated_torque" in missing:
            verdict += ", no rated torque"
        lines.append(
            f"| {s.joint} | {_g(s.peak_torque)} | {_g(s.rms_torque)} | {_g(s.cubic_mean_torque)} "
            f"| {_g(s.max_speed)} | {_g(s.positive_work)} "
            f"| {'-' if binding is None else binding.criterion} "
            f"| {'-' if binding is None else _g(binding.utilisation)} | {verdict} |"
        )
    return [*lines, ""]


def _holding_table(holding: Sequence[HoldingTorque]) -> list[str]:
    lines = [
        "Holding torque (gravity with the payload, worst configuration of the study):",
        "",
        "| variant | joint | holding torque [N*m] | at config_id | rated torque [N*m] "
        "| utilisation | verdict |",
        "|---|---|---|---|---|---|---|",
    ]
    for h in holding:
        share = h.utilisation
        verdict = "not rated" if share is None else "pass" if share <= 1.0 else "**FAIL**"
        lines.append(
            f"| {h.variant} | {h.joint} | {_g(h.torque)} | {h.config_id} "
            f"| {'-' if h.rated_torque is None else _g(h.rated_torque)} "
            f"| {'-' if share is None else _g(share)} | {verdict} |"
        )
    return [*lines, ""]


def duty_section(duty: StudyDuty) -> list[str]:
    """The ``## Duty cycles`` section's lines (``duty_cycle.csv`` has every figure)."""
    lines = [
        "",
        "## Duty cycles",
        "",
        "Each joint's loads over the repeated cycle against its drive's ratings: peak torque "
        "against the repeated peak, RMS torque against the rated torque, maximum speed against "
        "the speed limit, cubic-mean torque against the gear's average-torque limit "
        "(utilisation = demand / rating; the binding rating is the highest). Every figure and "
        "rating is in `duty_cycle.csv`; the samples and torques in `trajectories/`.",
        "",
    ]
    for item in duty.cycles:
        lines += _cycle_table(item)
    if duty.holding:
        lines += _holding_table(duty.holding)
    return lines


def duty_requirement_rows(verdicts: Sequence[DutyVerdict | HoldingVerdict]) -> list[str]:
    """Rows of the report's requirements table: requirement, verdict, joints checked, joints
    failed and the worst utilisation."""
    rows = []
    for v in verdicts:
        verdict = "pass" if v.passed else "**FAIL**"
        if isinstance(v, HoldingVerdict):
            checked, failed = len(v.torques), len(v.failed)
        else:
            checked, failed = v.checked, len({(f[0], f[1]) for f in v.failed}) + len(v.unrated)
        worst = "-" if v.worst is None else _g(v.worst)
        rows.append(f"| {v.text} | {verdict} | {checked} | {failed} | {worst} |")
    return rows
