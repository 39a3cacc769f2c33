"""Eigenvalue and singular-value extremes of stacks of small matrices, compiled and threaded.

Robot-independent: :func:`eigenvalue_range` (symmetric matrices, Householder
tridiagonalisation and implicit QL, ``csrc/eigenvalue_range.c``), :func:`eigenvalue_bounds`
(cheap bounds that tell which ranges are worth computing) and
:func:`singular_value_range` (tall matrices, one-sided Jacobi,
``csrc/singular_value_range.c``) give the same numbers as LAPACK's to rounding, several times
faster for 6 x 6 and 6 x 3 matrices. Without a C compiler they fall back to NumPy.
"""

from __future__ import annotations

import ctypes
import functools

import numpy as np
from numpy.typing import NDArray

from isodesign.dynamics.terms import FloatArray
from isodesign.errors import ModelError
from isodesign.native import CFunction, c_function, default_threads, load_library

SOURCES = ("eigenvalue_range.c", "singular_value_range.c")

EIGEN_MAX_SIZE = 64
"""Largest m that :func:`eigenvalue_range` computes in C (NumPy above)."""
BOUND_MARGIN = 1e-12
""":func:`eigenvalue_bounds` widens every bound by this times the largest absolute row sum
(``ISO_BOUND_MARGIN`` of the C kernel)."""
SINGULAR_MAX_COLUMNS = 6
"""Largest column count k that :func:`singular_value_range` accepts."""
SINGULAR_MAX_ROWS = 64
"""Largest row count m that :func:`singular_value_range` accepts."""


@functools.cache
def _library() -> ctypes.CDLL | None:
    """The compiled kernels, None without a working compiler."""
    return load_library("spectra", SOURCES)


@functools.cache
def _eigenvalue_function() -> CFunction | None:
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        _library(),
        "isodesign_eigenvalue_range",
        c_int,
        [pointer, ctypes.c_long, c_int, pointer, pointer, pointer, pointer, c_int],
    )


@functools.cache
def _bounds_function() -> CFunction | None:
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        _library(),
        "isodesign_eigenvalue_bounds",
        c_int,
        [pointer, ctypes.c_long, c_int, pointer, pointer, c_int],
    )


def _square_stack(
    matrices: FloatArray, scale: FloatArray | None, caller: str
) -> tuple[FloatArray, FloatArray | None]:
    """``matrices`` as a contiguous (..., m, m) stack and ``scale`` as (m,) weights, checked."""
    stack = np.ascontiguousarray(matrices, dtype=float)
    if stack.ndim < 2 or stack.shape[-1] != stack.shape[-2]:
        raise ModelError(f"{caller} needs (..., m, m) matrices, got {stack.shape=}")
    if scale is None:
        return stack, None
    size = stack.shape[-1]
    weights = np.ascontiguousarray(scale, dtype=float)
    if weights.shape != (size,):
        raise ModelError(
            f"scale needs {size} values for {size} x {size} matrices, got {weights.shape}"
        )
    return stack, weights


@functools.cache
def _singular_function() -> CFunction | None:
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        _library(),
        "isodesign_singular_value_range",
        ctypes.c_long,
        [pointer, ctypes.c_long, c_int, c_int, pointer, pointer, c_int],
    )


def eigenvalue_range(
    matrices: FloatArray,
    *,
    scale: FloatArray | None = None,
    where: NDArray[np.bool_] | None = None,
    threads: int | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest eigenvalues of a stack of symmetric matrices.

    The same numbers as ``np.linalg.eigvalsh(matrices)[..., 0]`` and ``[..., -1]`` (to rounding),
    several times faster for small matrices: compiled C (tridiagonalisation and implicit QL) on
    threads, NumPy when no C compiler is available. Only the lower triangle is read. A matrix's
    result does not depend on which others are computed with it, bit for bit.

    Args:
        matrices: (..., m, m) symmetric matrices, finite where computed.
        scale: (m,) ``s``: the eigenvalues of ``M_ab * (s_a * s_b)`` instead (None: of ``M``).
        where: Boolean array of shape ``matrices.shape[:-2]``: compute only these (NaN elsewhere).
        threads: Threads to use (default :func:`~isodesign.native.default_threads`).

    Returns:
        ``(lowest, highest)``, each of shape ``matrices.shape[:-2]``.
    """
    stack, weights = _square_stack(matrices, scale, "eigenvalue_range")
    shape, size = stack.shape[:-2], stack.shape[-1]
    chosen = None if where is None else np.ascontiguousarray(where, dtype=np.bool_)
    if chosen is not None and chosen.shape != shape:
        raise ModelError(f"where needs the shape {shape}, got {chosen.shape}")
    function = _eigenvalue_function()
    if function is None or size == 0 or size > EIGEN_MAX_SIZE:
        weighted = stack if weights is None else stack * (weights[:, None] * weights[None, :])
        if chosen is None:
            values = np.asarray(np.linalg.eigvalsh(weighted), dtype=float)
            return values[..., 0], values[..., -1]
        lowest, highest = np.full(shape, np.nan), np.full(shape, np.nan)
        if chosen.any():
            values = np.linalg.eigvalsh(weighted[chosen])
            lowest[chosen], highest[chosen] = values[..., 0], values[..., -1]
        return lowest, highest
    lowest = np.empty(shape) if chosen is None else np.full(shape, np.nan)
    highest = np.empty(shape) if chosen is None else np.full(shape, np.nan)
    failed = function(
        stack.ctypes.data,
        int(np.prod(shape)),
        size,
        None if weights is None else weights.ctypes.data,
        None if chosen is None else chosen.ctypes.data,
        lowest.ctypes.data,
        highest.ctypes.data,
        default_threads() if threads is None else threads,
    )
    if failed:
        raise MemoryError("eigenvalue_range: out of memory in the compiled kernel")
    return lowest, highest


def eigenvalue_bounds(
    matrices: FloatArray, *, scale: FloatArray | None = None, threads: int | None = None
) -> FloatArray:
    """Cheap bounds on the extreme eigenvalues of a stack of symmetric matrices.

    ``b[..., 0] <= lambda_min <= b[..., 1]`` and ``b[..., 2] <= lambda_max <= b[..., 3]``: the
    outer bounds from Gershgorin's discs, the inner ones from Rayleigh quotients (of the unit
    vectors, and of the columns with the largest and smallest diagonal entry), both tightened
    by Wolkowicz and Styan's bounds from the eigenvalues' mean and spread, each widened by
    :data:`BOUND_MARGIN` times the largest absolute row sum, far beyond the rounding of
    :func:`eigenvalue_range`, so its computed values lie inside too. Only the lower triangle is read; NaN for a matrix with a non-finite entry.

    Args:
        matrices: (..., m, m) symmetric matrices.
        scale: (m,) ``s``: bounds for ``M_ab * (s_a * s_b)`` instead (None: for ``M``).
        threads: Threads to use (default :func:`~isodesign.native.default_threads`).

    Returns:
        The bounds, of shape ``matrices.shape[:-2] + (4,)``.
    """
    stack, weights = _square_stack(matrices, scale, "eigenvalue_bounds")
    shape, size = stack.shape[:-2], stack.shape[-1]
    function = _bounds_function()
    if function is None or size == 0:
        return _numpy_bounds(stack, weights)
    bounds = np.empty((*shape, 4))
    function(
        stack.ctypes.data,
        int(np.prod(shape)),
        size,
        None if weights is None else weights.ctypes.data,
        bounds.ctypes.data,
        default_threads() if threads is None else threads,
    )
    return bounds


def _numpy_bounds(stack: FloatArray, weights: FloatArray | None) -> FloatArray:
    symmetric = np.tril(stack) + np.swapaxes(np.tril(stack, -1), -1, -2)
    if weights is not None:
        symmetric = symmetric * (weights[:, None] * weights[None, :])
    diagonal = np.diagonal(symmetric, axis1=-2, axis2=-1)
    radius = np.abs(symmetric).sum(axis=-1) - np.abs(diagonal)
    with np.errstate(invalid="ignore", divide="ignore"):
        quotients = [
            _rayleigh(symmetric, pick(diagonal, axis=-1)) for pick in (np.argmax, np.argmin)
        ]
        margin = BOUND_MARGIN * (np.abs(diagonal) + radius).max(axis=-1, initial=0.0)
        size = stack.shape[-1]
        mean = diagonal.mean(axis=-1) if size else np.zeros(stack.shape[:-2])
        centred = symmetric - mean[..., None, None] * np.eye(size)
        spread = np.sqrt((centred**2).sum(axis=(-2, -1)) / max(size, 1))
        root = np.sqrt(max(size - 1.0, 1.0))
        near, far = (
            (mean + spread / root, mean - spread / root),
            (mean + spread * root, mean - spread * root),
        )
        bounds = np.stack(
            [
                np.fmax((diagonal - radius).min(axis=-1, initial=np.inf), far[1]) - margin,
                np.fmin.reduce([diagonal.min(axis=-1, initial=np.inf), *quotients, near[1]])
                + margin,
                np.fmax.reduce([diagonal.max(axis=-1, initial=-np.inf), *quotients, near[0]])
                - margin,
                np.fmin((diagonal + radius).max(axis=-1, initial=-np.inf), far[0]) + margin,
            ],
            axis=-1,
        )
    bounds[~np.isfinite(margin)] = np.nan
    return bounds


def _rayleigh(matrices: FloatArray, column: NDArray[np.intp]) -> FloatArray:
    """``x^T A x / x^T x`` for ``x`` the ``column``-th column of each symmetric ``A`` (NaN if 0)."""
    x = np.take_along_axis(matrices, column[..., None, None], axis=-1)[..., 0]
    product = np.einsum("...ab,...b->...a", matrices, x)
    return np.einsum("...a,...a->...", x, product) / np.einsum("...a,...a->...", x, x)


def singular_value_range(
    matrices: FloatArray, *, threads: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest singular values of a stack of small tall matrices.

    The same numbers as ``np.linalg.svd(matrices, compute_uv=False)[..., -1]`` and ``[..., 0]``
    (to rounding: both are backward stable, so the smallest agrees to about
    ``eps * sigma_max``), several times faster: compiled one-sided (Hestenes) Jacobi on threads,
    NumPy when no C compiler is available. Jacobi rotates the columns themselves and never
    forms ``M^T M``, so a small singular value does not lose accuracy like ``eps * kappa^2``
    (and is to full relative precision for matrices that are ill-conditioned only through
    the scaling of their columns). It is exactly 0 for a zero column; like LAPACK's, it is
    about ``eps * sigma_max`` for other rank-deficient matrices.

    Args:
        matrices: (..., m, k) matrices with ``1 <= k <= 6`` and ``k <= m <= 64``, finite.
        threads: Threads to use (default :func:`~isodesign.native.default_threads`).

    Returns:
        ``(smallest, largest)``, each of shape ``matrices.shape[:-2]``.

    Raises:
        ModelError: A shape out of range, or a matrix with a NaN or infinite entry.
    """
    stack = np.ascontiguousarray(matrices, dtype=float)
    if stack.ndim < 2 or not (
        1 <= stack.shape[-1] <= SINGULAR_MAX_COLUMNS
        and stack.shape[-1] <= stack.shape[-2] <= SINGULAR_MAX_ROWS
    ):
        raise ModelError(
            f"singular_value_range needs (..., m, k) matrices with 1 <= k <= "
            f"{SINGULAR_MAX_COLUMNS} and k <= m <= {SINGULAR_MAX_ROWS}, got {stack.shape=} "
            "(pass wide matrices transposed; use np.linalg.svd for larger ones)"
        )
    shape, (rows, columns) = stack.shape[:-2], stack.shape[-2:]
    count = int(np.prod(shape))
    function = _singular_function()
    if function is None:
        bad = count - int(np.isfinite(stack).reshape(count, -1).all(axis=1).sum())
    else:
        smallest = np.empty(shape)
        largest = np.empty(shape)
        bad = function(
            stack.ctypes.data,
            count,
            rows,
            columns,
            smallest.ctypes.data,
            largest.ctypes.data,
            default_threads() if threads is None else threads,
        )
    if bad:
        raise ModelError(
            f"singular_value_range: {bad} of {count} matrices contain NaN or infinite values "
            "(zero the rows of singular configurations first)"
        )
    if function is None:
        values = np.linalg.svd(stack, compute_uv=False)
        return values[..., -1], values[..., 0]
    return smallest, largest
