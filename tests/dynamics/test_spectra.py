"""The small-matrix kernels: eigenvalue and singular-value extremes against LAPACK."""

from __future__ import annotations

import numpy as np
import pytest
from dynamics_support import SEED

from isodesign.dynamics import spectra
from isodesign.dynamics.spectra import eigenvalue_range, singular_value_range
from isodesign.errors import ModelError

EIGEN_TOLERANCE = 1e-12


def test_eigenvalue_range_matches_lapack() -> None:
    rng = np.random.default_rng(SEED)
    x = rng.normal(size=(500, 6, 6))
    matrices = np.concatenate(
        [
            x + np.swapaxes(x, -1, -2),
            np.zeros((1, 6, 6)),
            np.eye(6)[None] * 3.0,
            np.diag([1.0, 1.0, 2.0, 2.0, -3.0, -3.0])[None],
            np.outer(np.arange(6.0), np.arange(6.0))[None],
            1e-12 * (x[:3] + np.swapaxes(x[:3], -1, -2)),
        ]
    )
    lowest, highest = eigenvalue_range(matrices)
    expected = np.linalg.eigvalsh(matrices)
    scale = np.maximum(np.abs(expected).max(axis=1), 1e-300)
    assert (np.abs(lowest - expected[:, 0]) / scale).max() < EIGEN_TOLERANCE
    assert (np.abs(highest - expected[:, -1]) / scale).max() < EIGEN_TOLERANCE


def test_eigenvalue_range_keeps_the_batch_shape() -> None:
    x = np.random.default_rng(SEED).normal(size=(4, 3, 5, 5))
    lowest, highest = eigenvalue_range(x + np.swapaxes(x, -1, -2))
    assert lowest.shape == highest.shape == (4, 3)
    assert (lowest <= highest).all()


def test_eigenvalue_range_rejects_non_square() -> None:
    with pytest.raises(ModelError, match="needs"):
        eigenvalue_range(np.zeros((3, 4)))


SINGULAR_TOLERANCE = 1e-12
ILL_CONDITIONING = 1e8


def _orthonormal(rng: np.random.Generator, size: int, columns: int) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(size, size)))
    return q[:, :columns]


def _from_singular_values(
    rng: np.random.Generator, values: np.ndarray, rows: int = 6
) -> np.ndarray:
    """``U diag(values) V^T`` with random orthonormal U (rows x k) and V (k x k)."""
    k = values.shape[-1]
    return np.stack([_orthonormal(rng, rows, k) * s @ _orthonormal(rng, k, k).T for s in values])


def _singular_test_matrices() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(SEED)
    ill = np.geomspace(1.0, 1.0 / ILL_CONDITIONING, 3) * rng.uniform(1e-3, 1e3, (200, 1))
    deficient = np.column_stack([rng.uniform(0.5, 2.0, (100, 2)), np.zeros(100)])
    duplicated = rng.normal(size=(50, 6, 3))
    duplicated[:, :, 2] = duplicated[:, :, 0]
    zero_column = rng.normal(size=(50, 6, 3))
    zero_column[:, :, 1] = 0.0
    return {
        "random": rng.normal(size=(1000, 6, 3)),
        "scaled": rng.normal(size=(100, 6, 3)) * 10.0 ** rng.uniform(-250, 250, (100, 1, 1)),
        "ill-conditioned": _from_singular_values(rng, ill),
        "rank-deficient": np.concatenate(
            [_from_singular_values(rng, deficient), duplicated, zero_column, np.zeros((1, 6, 3))]
        ),
    }


@pytest.mark.parametrize(
    ("case", "relative_smallest"),
    [("random", True), ("scaled", True), ("ill-conditioned", False), ("rank-deficient", False)],
)
def test_singular_value_range_matches_lapack(case: str, relative_smallest: bool) -> None:
    """Largest to 1e-12 relative; smallest to 1e-12 relative to the largest (normwise), and
    to 1e-12 relative to itself for well-conditioned matrices.

    NOTE: the smallest cannot agree relatively when the matrix is ill-conditioned: rounding
    the entries of ``U diag V^T`` already moves it by about ``eps * sigma_max``, and both
    algorithms are (only) backward stable, so they agree to that (at kappa = 1e8, ~1e-8
    relative; against 40-digit arithmetic LAPACK is itself ~5e-9 off there).
    """
    matrices = _singular_test_matrices()[case]
    smallest, largest = singular_value_range(matrices)
    expected = np.linalg.svd(matrices, compute_uv=False)
    scale = np.maximum(expected[:, 0], 1e-300)
    assert (np.abs(largest - expected[:, 0]) / scale).max() < SINGULAR_TOLERANCE
    assert (np.abs(smallest - expected[:, -1]) / scale).max() < SINGULAR_TOLERANCE
    if relative_smallest:
        relative = np.abs(smallest - expected[:, -1]) / expected[:, -1]
        assert relative.max() < SINGULAR_TOLERANCE
    assert (smallest <= largest).all()


def test_singular_value_range_of_a_zero_column_is_zero() -> None:
    """So that ``condition_numbers`` gives inf (other rank deficiencies give ~eps * sigma_max)."""
    matrices = _singular_test_matrices()["rank-deficient"][-51:]  # a zero column, then zeros
    smallest, largest = singular_value_range(matrices)
    assert (smallest == 0.0).all()
    assert (largest[:-1] > 0.0).all() and largest[-1] == 0.0


def test_singular_value_range_is_relatively_accurate_for_graded_matrices() -> None:
    """Columns scaled over 8 decades (kappa ~ 1e8): every singular value to full precision,
    where LAPACK's bidiagonalisation may lose up to ``eps * kappa`` on the smallest."""
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    rng = np.random.default_rng(SEED)
    for _ in range(50):
        columns = np.array([1.0, 1e-4, 1e-8])[rng.permutation(3)]
        matrix = rng.normal(size=(6, 3)) * columns
        exact = mpmath.svd_r(mpmath.matrix(matrix.tolist()), compute_uv=False)
        smallest, largest = singular_value_range(matrix)
        assert abs(smallest / float(min(exact)) - 1.0) < SINGULAR_TOLERANCE
        assert abs(largest / float(max(exact)) - 1.0) < SINGULAR_TOLERANCE


@pytest.mark.parametrize(
    ("shape", "expected"), [((4, 3, 6, 3), (4, 3)), ((5, 2), ()), ((0, 6, 3), (0,))]
)
def test_singular_value_range_keeps_the_batch_shape(
    shape: tuple[int, ...], expected: tuple[int, ...]
) -> None:
    matrices = np.random.default_rng(SEED).normal(size=shape)
    smallest, largest = singular_value_range(matrices)
    assert smallest.shape == largest.shape == expected
    reference = np.linalg.svd(matrices, compute_uv=False)
    np.testing.assert_allclose(smallest, reference[..., -1], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(largest, reference[..., 0], rtol=SINGULAR_TOLERANCE)


def test_singular_value_range_threads_give_identical_results() -> None:
    matrices = np.random.default_rng(SEED).normal(size=(3000, 6, 3))
    one = singular_value_range(matrices, threads=1)
    four = singular_value_range(matrices, threads=4)
    np.testing.assert_array_equal(one[0], four[0])
    np.testing.assert_array_equal(one[1], four[1])


def test_singular_value_range_reads_strided_input() -> None:
    wide = np.random.default_rng(SEED).normal(size=(20, 6, 6))
    smallest, largest = singular_value_range(wide[:, :, ::2])
    reference = np.linalg.svd(wide[:, :, ::2], compute_uv=False)
    np.testing.assert_allclose(smallest, reference[:, -1], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(largest, reference[:, 0], rtol=SINGULAR_TOLERANCE)


@pytest.mark.parametrize("shape", [(6,), (3, 6), (8, 7), (65, 3), (6, 0)])
def test_singular_value_range_rejects_bad_shapes(shape: tuple[int, ...]) -> None:
    with pytest.raises(ModelError, match=r"needs \(\.\.\., m, k\) matrices with 1 <= k <= 6"):
        singular_value_range(np.zeros(shape))


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_singular_value_range_rejects_non_finite_matrices(value: float) -> None:
    matrices = np.random.default_rng(SEED).normal(size=(10, 6, 3))
    matrices[[2, 7], 1, 1] = value
    with pytest.raises(ModelError, match="2 of 10 matrices contain NaN or infinite"):
        singular_value_range(matrices)


def test_singular_value_range_falls_back_to_numpy(monkeypatch: pytest.MonkeyPatch) -> None:
    matrices = _singular_test_matrices()["random"][:50]
    compiled_values = singular_value_range(matrices)
    monkeypatch.setattr(spectra, "_singular_function", lambda: None)
    fallback = singular_value_range(matrices)
    np.testing.assert_allclose(fallback[0], compiled_values[0], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(fallback[1], compiled_values[1], rtol=SINGULAR_TOLERANCE)
    matrices[3, 0, 0] = np.nan
    with pytest.raises(ModelError, match="1 of 50 matrices contain NaN or infinite"):
        singular_value_range(matrices)


def test_eigenvalue_range_of_large_matrices_falls_back_to_lapack() -> None:
    x = np.random.default_rng(SEED).normal(size=(3, 70, 70))
    matrices = x + np.swapaxes(x, -1, -2)
    lowest, highest = eigenvalue_range(matrices)
    expected = np.linalg.eigvalsh(matrices)
    np.testing.assert_allclose(lowest, expected[:, 0], rtol=1e-12)
    np.testing.assert_allclose(highest, expected[:, -1], rtol=1e-12)


def test_eigenvalue_range_groups_give_the_same_bits_for_any_batch_size() -> None:
    """The QL iterations of neighbouring matrices are interleaved: no effect on the results."""
    x = np.random.default_rng(SEED).normal(size=(301, 6, 6))
    matrices = x + np.swapaxes(x, -1, -2)
    together = eigenvalue_range(matrices, threads=1)
    for index in (0, 1, 2, 150, 300):
        alone = eigenvalue_range(matrices[index : index + 1], threads=1)
        assert together[0][index] == alone[0][0] and together[1][index] == alone[1][0]


@pytest.mark.parametrize("shape", [(6, 3), (5, 4)])
def test_singular_value_range_groups_give_the_same_bits_for_any_batch_size(
    shape: tuple[int, int],
) -> None:
    """Neighbouring matrices are rotated in lockstep (a zero one and ones that need different
    sweep counts among them): no effect on the results."""
    matrices = np.random.default_rng(SEED).normal(size=(203, *shape))
    matrices[1] = 0.0
    matrices[2, :, 0] *= 1e-9  # graded columns: more sweeps than its neighbours
    matrices[5, :, 1] = matrices[5, :, 0]  # rank-deficient
    together = singular_value_range(matrices, threads=1)
    for index in (0, 1, 2, 3, 5, 100, 202):
        alone = singular_value_range(matrices[index : index + 1], threads=1)
        assert together[0][index] == alone[0][0] and together[1][index] == alone[1][0]
    assert together[0][1] == together[1][1] == 0.0


def _bound_test_matrices() -> np.ndarray:
    """Random symmetric matrices and the cases where the bounds are tight or the range is tiny
    against the norm: diagonal (inner and outer bounds meet), repeated, zero, rank one."""
    rng = np.random.default_rng(SEED)
    x = rng.normal(size=(400, 6, 6))
    return np.concatenate(
        [
            x + np.swapaxes(x, -1, -2),
            np.zeros((1, 6, 6)),
            np.diag([1.0, 1.0, 2.0, 2.0, -3.0, -3.0])[None],
            np.diag(rng.normal(size=6))[None],
            np.outer(np.arange(6.0), np.arange(6.0))[None],
            1e8 * np.eye(6)[None] + 1e-9 * (x[:3] + np.swapaxes(x[:3], -1, -2)),
        ]
    )


@pytest.mark.parametrize("scale", [None, np.array([1.0, 0.5, 2.0, 0.3, 1.7, 0.9])])
def test_eigenvalue_bounds_hold_lapack_and_the_kernel_values(scale: np.ndarray | None) -> None:
    matrices = _bound_test_matrices()
    weighted = matrices if scale is None else matrices * np.outer(scale, scale)
    bounds = spectra.eigenvalue_bounds(matrices, scale=scale)
    assert bounds.shape == (matrices.shape[0], 4)
    exact = np.linalg.eigvalsh(weighted)
    lowest, highest = eigenvalue_range(weighted)
    for low in (exact[:, 0], lowest):
        assert (bounds[:, 0] <= low).all() and (low <= bounds[:, 1]).all()
    for high in (exact[:, -1], highest):
        assert (bounds[:, 2] <= high).all() and (high <= bounds[:, 3]).all()
    # the diagonal matrices' bounds are their eigenvalues, widened by the margin only
    norm = np.abs(weighted[-6:-4]).sum(axis=-1).max(axis=-1)
    width = 2 * spectra.BOUND_MARGIN * norm
    np.testing.assert_allclose(bounds[-6:-4, 1] - bounds[-6:-4, 0], width, rtol=1e-3)
    np.testing.assert_allclose(bounds[-6:-4, 3] - bounds[-6:-4, 2], width, rtol=1e-3)


def test_eigenvalue_bounds_read_the_lower_triangle_and_fall_back_to_numpy(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    matrices = _bound_test_matrices()
    upper_garbage = matrices + np.triu(np.full((6, 6), 7.0), 1)
    compiled_bounds = spectra.eigenvalue_bounds(upper_garbage)
    np.testing.assert_array_equal(compiled_bounds, spectra.eigenvalue_bounds(matrices))
    monkeypatch.setattr(spectra, "_bounds_function", lambda: None)
    np.testing.assert_allclose(
        spectra.eigenvalue_bounds(upper_garbage), compiled_bounds, rtol=1e-12, atol=1e-300
    )


def test_eigenvalue_bounds_of_a_non_finite_matrix_are_nan() -> None:
    matrices = _bound_test_matrices()[:5].copy()
    matrices[2, 3, 1] = np.nan
    matrices[4] = np.inf
    bounds = spectra.eigenvalue_bounds(matrices)
    assert np.isnan(bounds[[2, 4]]).all() and np.isfinite(bounds[[0, 1, 3]]).all()


@pytest.mark.parametrize("threads", [1, 2])
def test_eigenvalue_range_where_and_scale_give_the_same_bits_as_the_whole_weighted_stack(
    threads: int,
) -> None:
    rng = np.random.default_rng(SEED)
    matrices = _bound_test_matrices()
    scale = np.array([1.0, 0.5, 2.0, 0.3, 1.7, 0.9])
    where = rng.random(matrices.shape[0]) < 0.3
    lowest, highest = eigenvalue_range(matrices, scale=scale, where=where, threads=threads)
    whole = eigenvalue_range(matrices * (scale[:, None] * scale[None, :]), threads=threads)
    np.testing.assert_array_equal(lowest[where], whole[0][where])
    np.testing.assert_array_equal(highest[where], whole[1][where])
    assert np.isnan(lowest[~where]).all() and np.isnan(highest[~where]).all()
    nothing = eigenvalue_range(matrices, where=np.zeros(matrices.shape[0], dtype=bool))
    assert np.isnan(nothing[0]).all()
    with pytest.raises(ModelError, match="where needs the shape"):
        eigenvalue_range(matrices, where=where[:-1])
    with pytest.raises(ModelError, match="scale needs 6 values"):
        eigenvalue_range(matrices, scale=scale[:3])


def test_eigenvalue_range_where_and_scale_fall_back_to_numpy(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    matrices = _bound_test_matrices()
    scale = np.array([1.0, 0.5, 2.0, 0.3, 1.7, 0.9])
    where = np.random.default_rng(SEED).random(matrices.shape[0]) < 0.5
    compiled_values = eigenvalue_range(matrices, scale=scale, where=where)
    monkeypatch.setattr(spectra, "_eigenvalue_function", lambda: None)
    fallback = eigenvalue_range(matrices, scale=scale, where=where)
    expected = np.linalg.eigvalsh(matrices[where] * np.outer(scale, scale))
    size = np.maximum(np.abs(expected).max(axis=1), 1e-300)
    for mine, theirs, column in zip(fallback, compiled_values, (0, -1), strict=True):
        assert np.isnan(mine[~where]).all() and np.isnan(theirs[~where]).all()
        assert (np.abs(mine[where] - expected[:, column]) / size).max() < EIGEN_TOLERANCE
        assert (np.abs(theirs[where] - expected[:, column]) / size).max() < EIGEN_TOLERANCE
