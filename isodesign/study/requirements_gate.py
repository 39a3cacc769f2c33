"""The requirements gate: check a study's stated bounds at every configuration.

Configurations outside the joint limits are not checked. A singular configuration fails
every bound under ``singular: fail`` (nothing is guaranteed there) and is skipped under
``singular: ignore``, except the bounds on ``f_iso`` and ``m_iso``: the force and moment held
at rest are statics, defined at a singular configuration too, and checked on their value
there. A configuration where no payload meets the payload levels (``max_payload`` empty)
fails a bound on ``max_payload``. ``together`` is met where every requirement row holds with
all its levels at once (:meth:`~isodesign.analysis.loads.requirement_rows.CapabilityRows.met`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import STATUSES, Status, defined_codes
from isodesign.study.duty_cycles.gate import DutyVerdict, HoldingVerdict, duty_violation_lines
from isodesign.study.study_file_schema import Requirements

WORST_SHOWN = 5
"""Violations listed per requirement (worst first)."""

LIMIT_JOINT_OF = {
    "a_iso": "a_limit_joint",
    "b_iso": "b_limit_joint",
    "e_max": "e_limit_joint",
    "f_iso": "f_limit_joint",
    "m_iso": "m_limit_joint",
    "together": "together_row",
}
UNITS = {
    "a_iso": "m/s^2",
    "b_iso": "rad/s^2",
    "e_max": "-",
    "kappa_Ev": "-",
    "kappa_Ew": "-",
    "f_iso": "N",
    "m_iso": "N*m",
    "max_payload": "kg",
    "together": "-",
}
STATIC_METRICS = frozenset({"f_iso", "m_iso"})
"""Checked at singular configurations too, on their value."""
ACTUATOR_CODED = frozenset({"f_iso", "m_iso"})
"""Metrics whose limiting code is an actuator, not a face."""
TOGETHER_COLUMN = "together_margin"
"""The summary column of the combined requirement's smallest row margin [-]."""


@dataclass(frozen=True)
class GateLabels:
    """The labels of one variant's limiting codes (index 0: none).

    Attributes:
        faces: Of the faces (``a_limit_joint`` ...: ``"2"``, ``"1+2"``).
        actuators: Of the actuators (``f_limit_joint``, ``m_limit_joint``).
        rows: Of the requirement rows (``together``'s limiting row).
    """

    faces: Sequence[str]
    actuators: Sequence[str] = ()
    rows: Sequence[str] = ()

    def of(self, metric: str) -> Sequence[str] | None:
        """The labels of ``metric``'s limiting codes (None: the code is its own label)."""
        chosen = (
            self.actuators
            if metric in ACTUATOR_CODED
            else self.rows
            if metric == "together"
            else self.faces
        )
        return chosen or None


@dataclass(frozen=True)
class Violation:
    """One configuration that breaks a bound.

    Attributes:
        variant: Variant name.
        config_id: Configuration id.
        value: The quantity there (NaN at a singular configuration).
        limit_joint: The limiting actuator as the tables write it (``2``, or ``1+2`` for the
            set of actuators of a redundant arm's face), ``None`` for condition numbers or
            singular configurations.
        status: Row status.
    """

    variant: str
    config_id: int
    value: float
    limit_joint: str | None
    status: str


UNCHECKED_REASONS = {
    Status.OUT_OF_LIMITS.value: "outside the joint limits",
    Status.SINGULAR.value: "singular (singular: ignore)",
}
"""How a configuration that no requirement checks is described."""


@dataclass(frozen=True)
class Verdict:
    """The outcome of one bound (``metric >= threshold`` or ``metric <= threshold``).

    Attributes:
        metric: Quantity name.
        side: ``min`` or ``max``.
        threshold: The bound.
        checked: Configurations checked (summed over variants).
        violated: Configurations that break it.
        worst: Up to :data:`WORST_SHOWN` violations, worst first.
        extreme: The worst value over the checked configurations (NaN if none).
        unchecked: ``(status, count)`` of the configurations not checked (summed over
            variants): outside the joint limits, or singular with ``singular: ignore``.
        absent_variants: ``(variant, why)`` for the variants the requirements name that the
            run does not have (``sized`` or ``selected`` after a sizing that found no design;
            ``why``: the sizing's status and reason, empty if unknown).
        title: How the requirement reads, when not ``metric >= threshold`` (``together``).
    """

    metric: str
    side: str
    threshold: float
    checked: int
    violated: int
    worst: tuple[Violation, ...]
    extreme: float
    unchecked: tuple[tuple[str, int], ...] = ()
    absent_variants: tuple[tuple[str, str], ...] = ()

    @property
    def passed(self) -> bool:
        """No configuration breaks the bound, and at least one was checked (a bound on a
        variant that does not exist, e.g. ``sized`` after a failed sizing, is not met)."""
        return self.violated == 0 and self.checked > 0 and not self.absent_variants

    title: str = ""

    @property
    def text(self) -> str:
        if self.title:
            return self.title
        sign = ">=" if self.side == "min" else "<="
        unit = UNITS[self.metric]
        return f"{self.metric} {sign} {self.threshold:g}" + ("" if unit == "-" else f" {unit}")

    @property
    def why_unchecked(self) -> str:
        """Why configurations were left out, e.g. ``126 outside the joint limits``."""
        reasons = [f"{count} {UNCHECKED_REASONS[status]}" for status, count in self.unchecked]
        return ", ".join(reasons) or "no configurations"

    @property
    def why_absent(self) -> list[str]:
        """Per missing variant, why (``no design was selected, ...; sizing infeasible: ...``)."""
        return [
            f"no design was selected, so variant {name!r} was not analysed; {why}"
            if why
            else f"variant {name!r} does not exist"
            for name, why in self.absent_variants
        ]


@dataclass(frozen=True)
class RequirementReport:
    """All verdicts of a study's requirements block.

    Attributes:
        verdicts: One per stated bound on the sweep's quantities.
        duty: One per required duty cycle, and the holding verdict if asked for.
    """

    verdicts: tuple[Verdict, ...]
    duty: tuple[DutyVerdict | HoldingVerdict, ...] = ()

    @property
    def passed(self) -> bool:
        return all(v.passed for v in self.verdicts) and all(v.passed for v in self.duty)


def check_requirements(
    requirements: Requirements,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    absent: Mapping[str, str] | None = None,
    labels: Mapping[str, GateLabels | Sequence[str]] | None = None,
) -> RequirementReport:
    """Check every bound of ``requirements`` on the per-variant summaries.

    Args:
        requirements: The study's requirements block.
        summaries: Per variant, numeric columns as written by the chunk worker
            (``a_iso`` ..., ``*_limit_joint``, ``status``), indexed by config_id.
        absent: Why a variant is missing, by name (the sizing's result variant when the
            sizing found no design: its status and reason).
        labels: Per variant, the labels of its limiting codes (:class:`GateLabels`, or the
            faces' labels alone, :func:`~isodesign.study.chunks.face_labels`); without them a
            code is its own label.

    Returns:
        One verdict per stated bound.
    """
    # a `sized` variant is absent when the sizing found no design; that failure is its own verdict
    names = [name for name in requirements.variants or summaries if name in summaries]
    missing = tuple(
        (v, (absent or {}).get(v, "")) for v in requirements.variants or () if v not in summaries
    )
    singular_fails = requirements.singular == "fail"
    named = {
        v: value if isinstance(value, GateLabels) else GateLabels(value)
        for v, value in (labels or {}).items()
    }
    checks = [
        (metric, side, float(threshold), "")
        for metric, bound in requirements.bounds().items()
        for side, threshold in (("min", bound.min), ("max", bound.max))
        if threshold is not None
    ]
    if requirements.together is not None and requirements.together.stated():
        checks.append(("together", "min", 0.0, together_text(requirements.together.stated())))
    verdicts = [
        _verdict(
            [
                _check_variant(
                    v,
                    summaries[v],
                    metric,
                    (side, threshold, singular_fails),
                    named[v].of(metric) if v in named else None,
                )
                for v in names
            ],
            metric,
            side,
            threshold,
            missing,
            title,
        )
        for metric, side, threshold, title in checks
    ]
    return RequirementReport(tuple(verdicts))


def together_text(levels: Mapping[str, float]) -> str:
    """How a combined requirement reads: ``a_iso 1 m/s^2 with f_iso 30 N together``."""
    return " with ".join(f"{name} {value:g} {UNITS[name]}" for name, value in levels.items()) + (
        " together"
    )


@dataclass(frozen=True)
class _VariantCheck:
    """One bound checked on one variant: what :class:`Verdict` sums over the variants.

    Attributes:
        checked: Configurations checked.
        violated: Configurations that break the bound.
        unchecked: Configurations not checked, by status.
        worst: The worst value where the quantity is defined, ``None`` if nowhere.
        found: The worst violations, each with its severity (larger is worse).
    """

    checked: int
    violated: int
    unchecked: dict[str, int]
    worst: float | None
    found: list[tuple[float, Violation]]


def _check_variant(
    variant: str,
    columns: Mapping[str, NDArray[Any]],
    metric: str,
    bound: tuple[str, float, bool],
    labels: Sequence[str] | None,
) -> _VariantCheck:
    """``metric`` of one variant's summary ``columns`` against ``bound``, ``(side, threshold,
    singular_fails)``: ``side`` ``min`` or ``max``; singular configurations fail it if
    ``singular_fails``, else are skipped. ``labels`` name the limiting codes."""
    side, threshold, singular_fails = bound
    status = columns["status"]
    values = columns[TOGETHER_COLUMN if metric == "together" else metric]
    defined = defined_codes(status)
    if metric in STATIC_METRICS:
        defined = status != Status.OUT_OF_LIMITS.code
    considered = defined | (status == Status.SINGULAR.code) if singular_fails else defined
    unchecked = {
        STATUSES[int(code)].value: int((status == code).sum())
        for code in np.unique(status[~considered]).tolist()
    }
    bad = defined & ((values < threshold) if side == "min" else (values > threshold))
    bad |= considered & ~defined
    if metric in ("max_payload", "together"):
        bad |= considered & np.isnan(values)  # no payload meets the levels; singular rows
    worst = None
    if defined.any():
        worst = values[defined].min() if side == "min" else values[defined].max()
    return _VariantCheck(
        int(considered.sum()),
        int(bad.sum()),
        unchecked,
        worst,
        _worst_violations(variant, columns, metric, side, np.flatnonzero(bad), labels),
    )


def _worst_violations(
    variant: str,
    columns: Mapping[str, NDArray[Any]],
    metric: str,
    side: str,
    index: NDArray[np.intp],
    labels: Sequence[str] | None,
) -> list[tuple[float, Violation]]:
    """The :data:`WORST_SHOWN` worst of the violating configurations ``index`` with their
    severity: the worst values first, singular rows (no value) after them; their limiting
    codes named by ``labels``."""
    status = columns["status"]
    values = columns[TOGETHER_COLUMN if metric == "together" else metric]
    severity = np.where(
        np.isnan(values[index]), -np.inf, values[index] * (-1 if side == "min" else 1)
    )
    top = np.argsort(-severity, kind="stable")[:WORST_SHOWN]
    joints = columns.get(LIMIT_JOINT_OF.get(metric, ""), None)
    found = []
    for k in top.tolist():
        i = int(index[k])
        code = 0 if joints is None else int(joints[i])
        joint = None if code == 0 else (str(code) if labels is None else labels[code])
        violation = Violation(variant, i, float(values[i]), joint, STATUSES[int(status[i])].value)
        found.append((float(severity[k]), violation))
    return found


def _verdict(
    checks: list[_VariantCheck],
    metric: str,
    side: str,
    threshold: float,
    missing: tuple[tuple[str, str], ...],
    title: str = "",
) -> Verdict:
    """One bound's verdict over the variants' ``checks``; ``missing``: the variants the
    requirements name that were not analysed, with why."""
    unchecked: dict[str, int] = {}
    extreme = np.nan
    for check in checks:
        for name, count in check.unchecked.items():
            unchecked[name] = unchecked.get(name, 0) + count
        if check.worst is not None:
            pick = min if side == "min" else max
            extreme = check.worst if np.isnan(extreme) else pick(extreme, check.worst)
    found = sorted((item for check in checks for item in check.found), key=lambda item: -item[0])
    return Verdict(
        metric,
        side,
        threshold,
        sum(check.checked for check in checks),
        sum(check.violated for check in checks),
        tuple(v for _, v in found[:WORST_SHOWN]),
        float(extreme),
        tuple(sorted(unchecked.items())),
        missing,
        title,
    )


def format_violations(
    report: RequirementReport, describe: Callable[[int], str] | None = None
) -> list[str]:
    """Plain-text lines naming every failed bound and its worst configurations.

    Args:
        report: The verdicts.
        describe: The joint values of a config_id as text (``[0, 33, -24, ...] deg``).
    """
    lines = []
    for verdict in report.verdicts:
        if verdict.passed:
            continue
        if verdict.violated == 0:
            why = verdict.why_absent
            if verdict.checked == 0 and (verdict.unchecked or not why):
                why.insert(0, f"no configuration was checked ({verdict.why_unchecked})")
            lines.append(f"requirement {verdict.text} not met: {'; '.join(why)}")
            continue
        lines += [f"requirement {verdict.text} not met: {why}" for why in verdict.why_absent]
        lines.append(
            f"requirement {verdict.text} violated at {verdict.violated} of {verdict.checked} "
            "configurations; worst:"
        )
        for v in verdict.worst:
            unit = UNITS[verdict.metric]
            value = (
                (
                    "none"
                    if verdict.metric == "max_payload" and v.status != "singular"
                    else "singular"
                )
                if np.isnan(v.value)
                else f"{v.value:.6g}" + ("" if unit == "-" else f" {unit}")
            )
            joint = "" if v.limit_joint is None else f", limiting joint {v.limit_joint}"
            where = ""
            if describe is not None:
                where = f", q = {describe(v.config_id)}"
            quantity = "margin" if verdict.metric == "together" else verdict.metric
            lines.append(
                f"  variant {v.variant}, config_id {v.config_id}{where}: {quantity} = {value}{joint}"
            )
    return lines + duty_violation_lines(report.duty)
