"""Configuration blocks made from plain data, in worker processes.

:func:`make_block` rebuilds the configurations ``start <= config_id < stop`` of a list, grid
or random set from the plain-data recipe of :class:`~isodesign.study.configurations.ConfigurationSet`.
This module needs only NumPy, so workers import it quickly. Random sets are drawn in fixed
blocks of :data:`RANDOM_BLOCK` rows from generators seeded by ``(seed, block)``: the values do
not depend on the chunk size, the backend or the worker count.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.arrays import BoolArray, FloatArray
from isodesign.errors import ConfigError

RANDOM_BLOCK = 65_536
"""Rows drawn per seeded generator of a random set."""

LIMIT_TOLERANCE = 1e-12
"""Slack [rad] of the joint-limit check, so a grid end written in degrees stays inside."""


@dataclass(frozen=True)
class ConfigurationBlock:
    """Configurations ``start <= config_id < stop``.

    Attributes:
        config_id: (m,) ids, 0-based.
        q: (m, n) joint values [rad].
        in_limits: (m,) False where a joint is outside its stated limits.
        extra: (m, k) per-row values written after the joint values (a workspace's target
            columns), or None.
    """

    config_id: NDArray[np.int64]
    q: FloatArray
    in_limits: BoolArray
    extra: FloatArray | None = None


def make_block(spec: dict[str, Any], start: int, stop: int) -> ConfigurationBlock:
    """Build the configurations ``start <= config_id < stop`` from plain data (worker side)."""
    ids = np.arange(start, stop, dtype=np.int64)
    kind = spec["kind"]
    if kind == "list":
        offset = spec.get("offset", 0)
        q = np.array(spec["values"][start - offset : stop - offset], dtype=float)
    elif kind == "grid":
        shape = tuple(len(a) for a in spec["axes"])
        index = np.unravel_index(ids, shape)
        q = np.column_stack(
            [np.asarray(a, dtype=float)[i] for a, i in zip(spec["axes"], index, strict=True)]
        )
    elif kind == "random":
        q = _random_rows(spec, start, stop)
    else:  # the schema rules it out; a hand-made recipe may not
        raise ConfigError(
            f"unknown configuration kind {kind!r} (list, grid or random)", key="configurations.kind"
        )
    q = q.reshape(len(ids), len(spec["limits"]))
    extra = None
    if "extra" in spec:
        offset = spec.get("offset", 0)
        extra = np.array(spec["extra"][start - offset : stop - offset], dtype=float)
    return ConfigurationBlock(ids, q, _in_limits(q, spec["limits"]), extra)


def _random_rows(spec: dict[str, Any], start: int, stop: int) -> FloatArray:
    low = np.array([lo for lo, _ in spec["bounds"]])
    high = np.array([hi for _, hi in spec["bounds"]])
    parts = []
    for block in range(
        start // RANDOM_BLOCK, (stop - 1) // RANDOM_BLOCK + 1 if stop > start else 0
    ):
        first = block * RANDOM_BLOCK
        lo, hi = max(start, first) - first, min(stop, first + RANDOM_BLOCK) - first
        rng = np.random.default_rng([spec["seed"], block])
        # rows lo..hi of the block's draws: each value is one 64-bit draw, skipped exactly
        rng.bit_generator.advance(lo * len(low))  # type: ignore[attr-defined]  # PCG64's, unstubbed
        parts.append(low + (high - low) * rng.random((hi - lo, len(low))))
    return np.concatenate(parts) if parts else np.zeros((0, len(low)))


def _in_limits(q: FloatArray, limits: list[list[float] | None]) -> BoolArray:
    inside = np.ones(q.shape[0], dtype=bool)
    for j, bound in enumerate(limits):
        if bound is not None:
            inside &= (q[:, j] >= bound[0] - LIMIT_TOLERANCE) & (
                q[:, j] <= bound[1] + LIMIT_TOLERANCE
            )
    return inside
