"""The duty part of the requirements gate: the named cycles within every stated rating, and
the holding torques within the rated torques.

Rule for ratings that are not stated: the rated torque is required (a cycle with no
continuous-torque check is not passed; the study file's validation asks for it, and a sized
variant without it fails the gate, saying so); every other rating is checked where the drive
states it and listed as not rated where it does not, which neither passes nor fails the gate.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the gate's verdicts are read without the dynamics
    from isodesign.study.duty_cycles.evaluation import HoldingTorque, StudyDuty, VariantCycle
    from isodesign.study.study_file_schema import Requirements

WORST_SHOWN = 5
"""Failed checks listed per verdict (worst first)."""


@dataclass(frozen=True)
class DutyVerdict:
    """One cycle of ``requirements.duty_cycles`` over the checked variants.

    Attributes:
        cycle: The cycle's name.
        checked: Joints checked (summed over variants).
        failed: ``(variant, joint, criterion, utilisation)`` of the failed checks, worst first.
        unrated: ``(variant, joint)`` of the joints without a rated torque.
        not_rated: ``(variant, joint, rating)`` of the other ratings not stated.
        worst: The highest utilisation of any check [-], None if none was made.
    """

    cycle: str
    checked: int
    failed: tuple[tuple[str, str, str, float], ...]
    unrated: tuple[tuple[str, str], ...]
    not_rated: tuple[tuple[str, str, str], ...]
    worst: float | None = None

    @property
    def passed(self) -> bool:
        return self.checked > 0 and not self.failed and not self.unrated

    @property
    def text(self) -> str:
        return f"duty cycle {self.cycle} within the drive ratings"


@dataclass(frozen=True)
class HoldingVerdict:
    """``requirements.holding`` over the checked variants.

    Attributes:
        torques: The worst holding torque of every joint of every checked variant.
    """

    torques: tuple[HoldingTorque, ...]

    @property
    def failed(self) -> tuple[HoldingTorque, ...]:
        """Joints over their rated torque, or without one, worst first."""
        bad = [h for h in self.torques if h.utilisation is None or h.utilisation > 1.0]
        return tuple(sorted(bad, key=lambda h: -(h.utilisation or float("inf"))))

    @property
    def passed(self) -> bool:
        return bool(self.torques) and not self.failed

    @property
    def worst(self) -> float | None:
        """The highest utilisation of a rated joint [-], None if none is rated."""
        shares = [h.utilisation for h in self.torques if h.utilisation is not None]
        return max(shares, default=None)

    @property
    def text(self) -> str:
        return "holding torque within the rated torque"


def check_duty_cycles(
    cycles: Sequence[str], evaluated: Sequence[VariantCycle], variants: Sequence[str]
) -> tuple[DutyVerdict, ...]:
    """One verdict per cycle named by the requirements, over ``variants``."""
    verdicts = []
    for cycle in cycles:
        items = [
            item
            for item in evaluated
            if item.result.statistics.cycle == cycle and item.variant in variants
        ]
        failed, unrated, not_rated, checked = [], [], [], 0
        shares: list[float] = []
        for item in items:
            for joint, missing in zip(item.result.joints, item.not_rated, strict=True):
                name = joint.statistics.joint
                checked += 1
                shares += [c.utilisation for c in joint.checks]
                failed += [
                    (item.variant, name, c.criterion, c.utilisation)
                    for c in joint.checks
                    if not c.passed
                ]
                if "rated_torque" in missing:
                    unrated.append((item.variant, name))
                not_rated += [(item.variant, name, r) for r in missing if r != "rated_torque"]
        failed.sort(key=lambda f: -f[3])
        verdicts.append(
            DutyVerdict(
                cycle,
                checked,
                tuple(failed),
                tuple(unrated),
                tuple(not_rated),
                max(shares, default=None),
            )
        )
    return tuple(verdicts)


def duty_verdicts(
    requirements: Requirements, duty: StudyDuty, variants: Sequence[str]
) -> tuple[DutyVerdict | HoldingVerdict, ...]:
    """The duty verdicts of ``requirements`` on the checked ``variants``."""
    verdicts: list[DutyVerdict | HoldingVerdict] = list(
        check_duty_cycles(requirements.duty_cycles or (), duty.cycles, variants)
    )
    if requirements.holding:
        verdicts.append(HoldingVerdict(tuple(h for h in duty.holding if h.variant in variants)))
    return tuple(verdicts)


def duty_violation_lines(verdicts: Sequence[DutyVerdict | HoldingVerdict]) -> list[str]:
    """Plain-text lines naming every failed duty requirement and its worst joints."""
    lines = []
    for verdict in verdicts:
        if verdict.passed:
            continue
        if isinstance(verdict, HoldingVerdict):
            lines.append(f"requirement {verdict.text} not met:")
            lines += [
                f"  variant {h.variant}, joint {h.joint}: |g| = {h.torque:.6g} N*m at config_id "
                f"{h.config_id}, "
                + (
                    "not rated (no rated_torque)"
                    if h.rated_torque is None
                    else f"rated {h.rated_torque:.6g} N*m (utilisation {h.utilisation:.3g})"
                )
                for h in verdict.failed[:WORST_SHOWN]
            ]
            continue
        lines.append(f"requirement {verdict.text} not met:")
        lines += [
            f"  variant {variant}, joint {joint}: {criterion} utilisation {share:.3g}"
            for variant, joint, criterion, share in verdict.failed[:WORST_SHOWN]
        ]
        lines += [
            f"  variant {variant}, joint {joint}: not rated (no rated_torque)"
            for variant, joint in verdict.unrated[:WORST_SHOWN]
        ]
        if verdict.checked == 0:
            lines.append("  no variant was checked")
    return lines
