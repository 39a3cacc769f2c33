"""Eigenvalue and singular-value extremes of stacks of small matrices, compiled and threaded.

Robot-independent: :func:`eigenvalue_range` (symmetric matrices, Householder
tridiagonalisation and implicit QL, ``csrc/eigenvalue_range.c``) and
:func:`singular_value_range` (tall matrices, one-sided Jacobi,
``csrc/singular_value_range.c``) give the same numbers as LAPACK's to rounding, several times
faster for 6 x 6 and 6 x 3 matrices. Without a C compiler they fall back to NumPy.
"""

from __future__ import annotations

import ctypes
import functools

import numpy as np

from isodesign.dynamics.terms import FloatArray
from isodesign.errors import ModelError
from isodesign.native import c_function, default_threads, load_library

SOURCES = ("eigenvalue_range.c", "singular_value_range.c")

EIGEN_MAX_SIZE = 64
"""Largest m that :func:`eigenvalue_range` computes in C (NumPy above)."""
SINGULAR_MAX_COLUMNS = 6
"""Largest column count k that :func:`singular_value_range` accepts."""
SINGULAR_MAX_ROWS = 64
"""Largest row count m that :func:`singular_value_range` accepts."""


@functools.cache
def _library() -> ctypes.CDLL | None:
    """The compiled kernels, None without a working compiler."""
    return load_library("spectra", SOURCES)


@functools.cache
def _eigenvalue_function() -> ctypes._CFuncPtr | None:
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        _library(),
        "isodesign_eigenvalue_range",
        c_int,
        [pointer, ctypes.c_long, c_int, pointer, pointer, c_int],
    )


@functools.cache
def _singular_function() -> ctypes._CFuncPtr | None:
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        _library(),
        "isodesign_singular_value_range",
        ctypes.c_long,
        [pointer, ctypes.c_long, c_int, c_int, pointer, pointer, c_int],
    )


def eigenvalue_range(
    matrices: FloatArray, *, threads: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest eigenvalues of a stack of symmetric matrices.

    The same numbers as ``np.linalg.eigvalsh(matrices)[..., 0]`` and ``[..., -1]`` (to rounding),
    several times faster for small matrices: compiled C (tridiagonalisation and implicit QL) on
    threads, NumPy when no C compiler is available. Only the lower triangle is read.

    Args:
        matrices: (..., m, m) symmetric matrices, finite.
        threads: Threads to use (default :func:`~isodesign.native.default_threads`).

    Returns:
        ``(lowest, highest)``, each of shape ``matrices.shape[:-2]``.
    """
    stack = np.ascontiguousarray(matrices, dtype=float)
    if stack.ndim < 2 or stack.shape[-1] != stack.shape[-2]:
        raise ModelError(f"eigenvalue_range needs (..., m, m) matrices, got {stack.shape=}")
    shape, size = stack.shape[:-2], stack.shape[-1]
    function = _eigenvalue_function()
    if function is None or size == 0 or size > EIGEN_MAX_SIZE:
        values = np.linalg.eigvalsh(stack)
        return values[..., 0], values[..., -1]
    lowest = np.empty(shape)
    highest = np.empty(shape)
    function(
        stack.ctypes.data,
        int(np.prod(shape)),
        size,
        lowest.ctypes.data,
        highest.ctypes.data,
        default_threads() if threads is None else threads,
    )
    return lowest, highest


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
