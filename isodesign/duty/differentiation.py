"""Derivatives of logged joint values, and the test that says they look noisy.

With SciPy installed the samples are interpolated by a cubic spline (periodic when the log
ends where it starts, else not-a-knot) and the spline is differentiated at the samples;
without SciPy, second-order central differences (``numpy.gradient``, one-sided at the ends).

Noise test: differentiation amplifies measurement noise, which then sits at the highest
frequencies. The derivative ``y`` of each joint is compared with its 5-sample centred moving
average ``m``; if ``sum((y - m)^2) / sum((y - mean(y))^2)`` exceeds :data:`NOISE_RATIO`, more
than that share of its variation is at frequencies a smooth motion sampled finely does not have
(about 2e-4 for a sine sampled 50 times per period), and a :class:`NoisyDerivativeWarning` says so.
"""

from __future__ import annotations

import warnings

import numpy as np

from isodesign.arrays import FloatArray

NOISE_RATIO = 0.05
"""Share of a derivative's variation above the moving average's pass band that is called noise."""
SMOOTHING_WINDOW = 5
CLOSED_TOLERANCE = 1e-12
"""A log whose last row differs from its first by at most this (relative) is periodic."""


class NoisyDerivativeWarning(UserWarning):
    """A derivative of logged samples is dominated by high-frequency content (noise)."""


def high_frequency_ratio(values: FloatArray) -> FloatArray:
    """(n,) the noise ratio of the module docstring of each column of ``values`` (N, n); 0 for a
    constant column."""
    window = np.ones(SMOOTHING_WINDOW) / SMOOTHING_WINDOW
    half = SMOOTHING_WINDOW // 2
    ratios = np.zeros(values.shape[1])
    if values.shape[0] <= SMOOTHING_WINDOW:
        return ratios
    for j in range(values.shape[1]):
        column = values[:, j]
        smooth = np.convolve(column, window, mode="valid")
        residual = column[half : half + smooth.size] - smooth
        spread = np.sum((column - column.mean()) ** 2)
        ratios[j] = np.sum(residual**2) / spread if spread > 0 else 0.0
    return ratios


def _spline_derivative(t: FloatArray, values: FloatArray) -> FloatArray:
    from scipy.interpolate import CubicSpline

    scale = max(1.0, float(np.max(np.abs(values))))
    closed = np.allclose(values[0], values[-1], rtol=0.0, atol=CLOSED_TOLERANCE * scale)
    if closed and t.size > 3:
        ends = values.copy()
        ends[-1] = ends[0]
        return CubicSpline(t, ends, bc_type="periodic")(t, 1)
    return CubicSpline(t, values, bc_type="not-a-knot")(t, 1)


def differentiate(t: FloatArray, values: FloatArray, label: str) -> FloatArray:
    """(N, n) time derivative of ``values`` (N, n) sampled at ``t`` (see the module docstring).

    Args:
        t: (N,) strictly increasing times [s].
        values: (N, n) samples.
        label: Names the samples in the noise warning (``file: q``).
    """
    try:
        derivative = _spline_derivative(t, values)
    except ImportError:
        derivative = np.gradient(values, t, axis=0, edge_order=2 if t.size > 2 else 1)
    ratios = high_frequency_ratio(derivative)
    noisy = np.flatnonzero(ratios > NOISE_RATIO)
    if noisy.size:
        joints = ", ".join(f"joint {j + 1} ({ratios[j]:.0%})" for j in noisy)
        warnings.warn(
            f"{label}: the derivative looks noisy: {joints} of its variation is at the highest "
            "frequencies; log velocities and accelerations, or filter the positions",
            NoisyDerivativeWarning,
            stacklevel=3,
        )
    return derivative
