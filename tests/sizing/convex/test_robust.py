"""Sizing never calls a feasible problem infeasible: near-singular sweeps, rows over many
decades, a failing solver; true infeasibility is still proven and named; exclusion by kappa(J)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.coefficients import (
    RequirementCoefficients,
    RequirementLevels,
    requirement_coefficients,
)
from isodesign.sizing.convex import clarabel
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.outcome.bound_checks import LARGEST_DRIVE_TORQUE
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

RANDOM_STUDY = {
    "name": "random_puma",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {"kind": "random", "count": 20000, "seed": 11},
    "analyses": ["isotropy"],
}
REQUIREMENTS = {"a_iso": 0.5, "b_iso": 2.0, "e_max": 0.05}
LEVELS = RequirementLevels(0.5, 2.0, 0.05)


@pytest.fixture(scope="module")
def random_study(tmp_path_factory):
    """The 20,000 random PUMA 560 configurations of a study file, as the runner gives them."""
    folder = tmp_path_factory.mktemp("random")
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump({**RANDOM_STUDY, "sizing": {"requirements": REQUIREMENTS}}))
    study = load_study(path)
    block = study.configurations.block(0, study.configurations.count)
    return study, block.q[block.in_limits], np.flatnonzero(block.in_limits)


def test_20000_random_configurations_solve_to_the_closed_form(random_study):
    study, q, ids = random_study
    assert q.shape == (20000, 6)
    result = size_design(study.spec.sizing, study.robot, q, config_ids=ids)
    assert result.status == "optimal", result.message
    assert "fallback" not in result.manifest, result.manifest.get("lp_failure")
    coefficients = requirement_coefficients(evaluate_operational(study.robot, q))
    assert not coefficients.singular.any()
    required = coefficients.required_symmetric(LEVELS)
    closed = required.max(axis=0)
    np.testing.assert_allclose(result.torque_bound, closed, rtol=1e-6)
    assert result.verification is not None and result.verification.met
    # the configurations that drive the answer are named, with kappa(J) and the median ratio
    drivers = result.manifest["drivers"]
    for joint, entry in enumerate(drivers):
        assert entry["driving_config"] == int(np.argmax(required[:, joint]))
        assert entry["over_median"] == pytest.approx(
            closed[joint] / np.median(required[:, joint]), rel=1e-6
        )
    kappa = pinocchio_kappa(study.robot, q[[d["driving_config"] for d in drivers]])
    np.testing.assert_allclose([d["kappa_J"] for d in drivers], kappa, rtol=1e-6)
    assert result.manifest["lp_rows"] < result.manifest["full_rows"] / 100
    warning, *beyond = result.warnings
    assert "near-singular configurations dominate" in warning
    assert "sizing.exclude: {kappa_J_above: 1000}" in warning
    # and the bounds they ask for (the closed form's), beyond any drive, are flagged
    too_large = np.flatnonzero(closed > LARGEST_DRIVE_TORQUE)
    joints = ", ".join(f"{j + 1} ({result.torque_bound[j]:.4g} N*m)" for j in too_large)
    assert too_large.size and len(beyond) == 1
    assert beyond[0].startswith(f"the sized torque bound of joint(s) {joints} exceeds any drive")


def pinocchio_kappa(robot, q: np.ndarray) -> np.ndarray:
    """kappa(J) from pinocchio's frame Jacobian, independently of the compiled dynamics."""

    from isodesign.reference.pinocchio_model import build_pinocchio_model

    reference = build_pinocchio_model(robot)
    values = []
    for config in q:
        s = np.linalg.svd(reference.tool_jacobian(config), compute_uv=False)
        values.append(s[0] / s[-1])
    return np.array(values)


def test_exclusion_leaves_out_exactly_the_configurations_above_the_threshold(random_study):
    study, q, ids = random_study
    op = evaluate_operational(study.robot, q)
    rng = np.random.default_rng(3)
    worst = np.argsort(op.jacobian_conditioning)[:400]  # the most singular, and a sample
    sample = np.concatenate([rng.choice(q.shape[0], 300, replace=False), worst])
    kappa = dict(zip(sample.tolist(), pinocchio_kappa(study.robot, q[sample]), strict=True))
    spec = SizingSpec.model_validate(
        {"requirements": REQUIREMENTS, "exclude": {"kappa_J_above": 1000}}
    )
    result = size_design(spec, study.robot, q, config_ids=ids)
    excluded = result.manifest["excluded"]
    left_out = set(excluded["config_ids"])
    assert excluded["count"] == len(left_out) > 0 and excluded["kappa_J_above"] == 1000
    for k, value in kappa.items():
        if abs(value / 1000 - 1) > 1e-6:
            assert (int(ids[k]) in left_out) == (value > 1000), (k, value)
    assert left_out == set(ids[1.0 / op.jacobian_conditioning > 1000].tolist())
    assert result.manifest["configurations"] == 20000 - excluded["count"]
    assert result.status == "optimal" and result.verification.met
    kept = np.setdiff1d(np.arange(q.shape[0]), sorted(left_out))
    closed = requirement_coefficients(op.take(kept)).required_symmetric(LEVELS).max(axis=0)
    np.testing.assert_allclose(result.torque_bound, closed, rtol=1e-6)


def hard_coefficients(count: int, dof: int, seed: int) -> RequirementCoefficients:
    """Rows spread over 1e-3 .. 1e7 N*m (log-uniform), as a sweep past singularities makes."""
    rng = np.random.default_rng(seed)

    def spread(*shape: int) -> np.ndarray:
        return 10.0 ** rng.uniform(-3, 7, size=shape)

    return RequirementCoefficients(
        q=np.zeros((count, dof)),
        linear=spread(count, dof),
        angular=spread(count, dof),
        velocity_upper=spread(count, dof),
        velocity_lower=spread(count, dof),
        gravity=spread(count, dof) * rng.choice([-1.0, 1.0], size=(count, dof)),
        singular=np.zeros(count, dtype=bool),
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_rows_over_ten_decades_solve_never_infeasible(seed):
    coefficients = hard_coefficients(5000, 6, seed)
    levels = RequirementLevels(1.0, 3.0, 0.7)
    gears = np.array([100.0, 80.0, 60.0, 40.0, 40.0, 30.0])
    sizing = ConvexSizing(coefficients, gear_ratios=gears, baseline=np.full(6, 1e-2))
    solution = sizing.lp_min_cost(levels)
    assert solution.status == "optimal" and "fallback" not in solution.details
    closed = coefficients.required_symmetric(levels).max(axis=0)
    np.testing.assert_allclose(solution.torque_bound, closed, rtol=1e-6)
    np.testing.assert_allclose(sizing.min_cost(levels).torque_bound, closed, rtol=1e-15)
    budget = 3.0 * float(np.sum(closed))
    scaled = sizing.max_scale(levels, budget)
    assert scaled.status in ("optimal", "optimal_inaccurate", "solver_error")
    _check_max_scale(coefficients, levels, scaled, budget, np.full(6, 1e-2))


def _check_max_scale(coefficients, levels, solution, budget, baseline):
    """Feasible at t, and no design meets 1.000001 t within the budget (closed form)."""
    t = solution.scale
    need_at = lambda s: np.maximum(  # noqa: E731
        np.max(
            np.maximum(
                coefficients.gravity + s * coefficients.dynamic_upper(levels),
                -coefficients.gravity + s * coefficients.dynamic_lower(levels),
            ),
            axis=0,
        ),
        baseline,
    )
    assert np.all(solution.torque_bound >= need_at(t) * (1 - 1e-7))
    assert np.sum(solution.torque_bound - baseline) <= budget * (1 + 1e-7)
    assert np.sum(need_at(t * (1 + 1e-6)) - baseline) > budget


def test_a_failing_solver_falls_back_to_the_exact_answer(puma, puma_q, monkeypatch):
    coefficients = requirement_coefficients(evaluate_operational(puma, puma_q))
    levels = RequirementLevels(5.0, 20.0, 0.5)
    fine = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)
    reference_cost, reference_scale = fine.lp_min_cost(levels), fine.max_scale(levels, 40.0)
    assert "fallback" not in reference_cost.details
    monkeypatch.setattr(clarabel, "timed_solve", lambda problem: (0.0, "Clarabel failed: forced"))
    broken = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)
    cost = broken.lp_min_cost(levels)
    assert cost.status == "optimal" and cost.details["fallback"] == "closed_form"
    assert "Clarabel failed: forced" in cost.message
    np.testing.assert_allclose(cost.torque_bound, reference_cost.torque_bound, rtol=1e-6)
    scaled = broken.max_scale(levels, 40.0)
    assert scaled.status == "optimal" and scaled.details["fallback"] == "bisection"
    assert scaled.scale == pytest.approx(reference_scale.scale, rel=1e-7)
    _check_max_scale(coefficients, levels, scaled, 40.0, puma.torque_upper)


def test_a_solver_verdict_of_infeasible_is_not_believed(puma, puma_q, monkeypatch):
    """Clarabel saying "infeasible" on a feasible problem gives the exact answer, not a verdict."""
    coefficients = requirement_coefficients(evaluate_operational(puma, puma_q))
    levels = RequirementLevels(5.0, 20.0, 0.5)
    monkeypatch.setattr(clarabel, "SOLVED", ())
    sizing = ConvexSizing(
        coefficients, gear_ratios=puma.gear_ratios, shared_motors=((3, 4, 5),), caps=[1e4] * 6
    )
    solution = sizing.lp_min_cost(levels)
    assert solution.status == "optimal" and solution.details["fallback"] == "closed_form"
    np.testing.assert_allclose(solution.torque_bound, sizing.closed_form(levels), rtol=1e-12)


def test_true_infeasibility_is_proven_and_names_joint_configuration_and_cap(puma, puma_q):
    coefficients = requirement_coefficients(evaluate_operational(puma, puma_q))
    levels = RequirementLevels(5.0, 20.0, 0.5)
    required = coefficients.required_symmetric(levels)
    caps = np.full(6, np.inf)
    caps[2] = 0.8 * required[:, 2].max()
    ids = np.arange(puma_q.shape[0]) + 1000
    solution = ConvexSizing(
        coefficients, gear_ratios=puma.gear_ratios, caps=caps, config_ids=ids
    ).min_cost(levels)
    assert solution.status == "infeasible"
    config = int(ids[np.argmax(required[:, 2])])
    assert (solution.limiting_joint, solution.limiting_config) == (3, config)
    assert f"joint 3 needs {required[:, 2].max():.6g} N*m" in solution.message
    assert f"at configuration {config}, driven by " in solution.message
    assert f"N*m), above its cap of {caps[2]:.6g} N*m" in solution.message
    assert solution.details["proof"].startswith("closed form")
