"""The sampled joint trajectory of one duty cycle and the time weights every cycle integral uses.

Conventions: the samples ``t_0 < ... < t_{N-1}`` span exactly one period ``T = t_{N-1} - t_0``;
the last sample is the first instant of the next repetition (a closed cycle has the same state
there as at ``t_0``). Integrals over the cycle use the trapezoidal rule on these samples, so the
closing interval is ``[t_{N-2}, t_{N-1}]`` and no sample is counted twice across repetitions.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError


def _frozen(values: object) -> FloatArray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Joint positions, velocities and accelerations of one cycle at N samples.

    Args:
        name: The cycle's name (``trajectories/<name>.csv``).
        t: (N,) sample times [s], strictly increasing, N >= 2.
        q: (N, n) joint positions [rad] (m for a prismatic joint).
        qd: (N, n) joint velocities [rad/s].
        qdd: (N, n) joint accelerations [rad/s^2].
        payload: (N,) payload mass held at the tool point [kg], or None for the robot's own
            payload throughout.
        sample_period: The nominal sample period [s] (the last interval of a generated cycle
            may be shorter), or None for irregular samples.
    """

    name: str
    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    payload: FloatArray | None
    sample_period: float | None = None

    def __post_init__(self) -> None:
        for field_name in ("t", "q", "qd", "qdd", "payload"):
            if getattr(self, field_name) is not None:
                object.__setattr__(self, field_name, _frozen(getattr(self, field_name)))
        count = self.t.shape[0]
        if self.t.ndim != 1 or count < 2:
            raise ConfigError("a trajectory needs at least 2 samples in a 1-D time array", key="t")
        if not np.all(np.diff(self.t) > 0):
            raise ConfigError("sample times must be strictly increasing", key="t")
        dof = self.q.shape[1] if self.q.ndim == 2 else -1
        for field_name in ("q", "qd", "qdd"):
            shape = getattr(self, field_name).shape
            if dof < 1 or shape != (count, dof):
                raise ConfigError(
                    f"{field_name} has shape {shape}, (N, n) with N = {count} is needed",
                    key=field_name,
                )
        if self.payload is not None and self.payload.shape != (count,):
            raise ConfigError(
                f"payload has shape {self.payload.shape}, ({count},) is needed", key="payload"
            )

    @property
    def count(self) -> int:
        """N, the number of samples."""
        return int(self.t.shape[0])

    @property
    def dof(self) -> int:
        """n, the number of joints."""
        return int(self.q.shape[1])

    @property
    def period(self) -> float:
        """T = t_{N-1} - t_0 [s], the duration of one repetition."""
        return float(self.t[-1] - self.t[0])

    @functools.cached_property
    def weights(self) -> FloatArray:
        """(N,) trapezoidal quadrature weights [s] of :func:`cycle_weights`."""
        return cycle_weights(self.t)


def cycle_weights(t: FloatArray) -> FloatArray:
    """Trapezoidal weights [s] over one period: ``sum(w * f)`` integrates samples ``f`` of a
    piecewise-linear function over ``[t_0, t_{N-1}]``; the weights sum to the period."""
    steps = np.diff(np.asarray(t, dtype=float))
    weights = np.zeros(steps.size + 1)
    weights[:-1] += 0.5 * steps
    weights[1:] += 0.5 * steps
    return weights


def cycle_integral(weights: FloatArray, values: FloatArray) -> FloatArray:
    """``sum_k w_k values_k`` over the samples (axis 0) of (N,) or (N, n) ``values``: the integral
    over the cycle (an element-wise sum: a BLAS product threads, which costs more than it saves
    on a shared machine)."""
    values = np.asarray(values)
    column = weights if values.ndim == 1 else weights[:, None]
    return np.sum(column * values, axis=0)
