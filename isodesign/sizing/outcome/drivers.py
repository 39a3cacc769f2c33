"""Which configurations drive a sized design, and whether a few near-singular ones dominate it.

Per joint: the configuration whose requirement sets the bound, the condition number ``kappa(J)``
there, and how many times the joint's median requirement over the configurations it is. Near a
singularity a requirement grows like ``1 / sigma_min(J)``, so a random sweep that passes close
to one can ask for a bound orders of magnitude above what every other configuration needs;
:func:`dominance_warning` says so, and ``sizing.exclude: {kappa_J_above: K}`` leaves such
configurations out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray

DOMINANT_RATIO = 10.0
"""A joint's bound this many times its median requirement counts as dominated..."""
NEAR_SINGULAR_KAPPA = 100.0
"""... when the configuration that sets it has ``kappa(J)`` above this."""
SUGGESTED_KAPPA = 1000.0
"""The ``kappa_J_above`` a warning suggests."""


@dataclass(frozen=True, eq=False)
class Drivers:
    """Per joint, what sets its bound.

    Attributes:
        config: (n,) ``config_id`` of the configuration with the largest requirement.
        kappa: (n,) ``kappa(J) = sigma_max / sigma_min`` there [-].
        over_median: (n,) that requirement over the joint's median requirement [-].
        near_singular: Configurations with ``kappa(J) > SUGGESTED_KAPPA``.
    """

    config: np.ndarray
    kappa: FloatArray
    over_median: FloatArray
    near_singular: int

    @property
    def dominated(self) -> np.ndarray:
        """(n,) joints whose bound is set by a near-singular configuration far above the rest."""
        return (self.over_median >= DOMINANT_RATIO) & (self.kappa >= NEAR_SINGULAR_KAPPA)

    def to_manifest(self) -> list[dict[str, object]]:
        return [
            {
                "joint": j + 1,
                "driving_config": int(self.config[j]),
                "kappa_J": float(self.kappa[j]),
                "over_median": float(self.over_median[j]),
            }
            for j in range(self.config.size)
        ]


def kappa_of(conditioning: FloatArray) -> FloatArray:
    """``kappa(J)`` from ``sigma_min / sigma_max`` (``inf`` where singular)."""
    with np.errstate(divide="ignore"):
        return np.where(conditioning > 0, 1.0 / np.asarray(conditioning, dtype=float), np.inf)


def nan_median(values: FloatArray) -> FloatArray:
    """(n,) median of each column of (N, n) ``values`` over its non-NaN entries (NaN if none):
    ``np.nanmedian(values, axis=0)``, the same numbers without its cost (it imports
    ``numpy.ma``): the middle entry, or the mean of the two middle ones."""
    columns = (column[~np.isnan(column)] for column in np.asarray(values, dtype=float).T)
    return np.array([_middle(c) for c in columns])


def _middle(values: FloatArray) -> float:
    """The median of NaN-free (m,) ``values`` (NaN if empty)."""
    m = values.size
    if m == 0:
        return float("nan")
    half = m // 2
    if m % 2:
        return float(np.partition(values, half)[half])
    low, high = np.partition(values, (half - 1, half))[half - 1 : half + 1]
    return float((low + high) / 2.0)


def driving_configurations(
    required: FloatArray, conditioning: FloatArray, config_ids: np.ndarray
) -> Drivers:
    """Drivers from (N, n) requirements [N*m], (N,) ``sigma_min / sigma_max`` and the ids."""
    kappa = kappa_of(conditioning)
    binding = np.nanargmax(required, axis=0)
    joints = np.arange(required.shape[1])
    median = nan_median(np.abs(required))
    with np.errstate(divide="ignore", invalid="ignore"):
        over = np.where(median > 0, required[binding, joints] / median, np.nan)
    return Drivers(
        config=np.asarray(config_ids)[binding],
        kappa=kappa[binding],
        over_median=over,
        near_singular=int(np.sum(kappa > SUGGESTED_KAPPA)),
    )


def dominance_warning(drivers: Drivers, excluded_above: float | None = None) -> str | None:
    """One sentence when near-singular configurations dominate the design, else None
    (``excluded_above``: the ``kappa_J_above`` already applied)."""
    dominated = np.flatnonzero(drivers.dominated)
    if dominated.size == 0:
        return None
    parts = []
    for config in dict.fromkeys(int(drivers.config[j]) for j in dominated):
        joints = [int(j) for j in dominated if drivers.config[j] == config]
        names = ", ".join(str(j + 1) for j in joints)
        ratio = float(np.max(drivers.over_median[joints]))
        parts.append(
            f"configuration {config} (kappa(J) {drivers.kappa[joints[0]]:.3g}) sets joint"
            f"{'s' if len(joints) > 1 else ''} {names} at up to {ratio:.3g} x the median requirement"
        )
    advice = (
        f"{drivers.near_singular} configuration(s) have kappa(J) > {SUGGESTED_KAPPA:g}: "
        f"leave them out with sizing.exclude: {{kappa_J_above: {SUGGESTED_KAPPA:g}}}"
    )
    if excluded_above is not None:
        advice = (
            f"configurations with kappa(J) > {excluded_above:g} are already left out: a lower "
            "sizing.exclude.kappa_J_above leaves out more"
        )
    return (
        "a few near-singular configurations dominate the design: "
        + "; ".join(parts)
        + ". "
        + advice
    )
