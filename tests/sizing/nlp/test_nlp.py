"""Nonlinear sizing: exact affine basis, agreement with the convex optimum, re-analysis, limits."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio
from isodesign.sizing.affine import affine_terms
from isodesign.sizing.design import sized_robot
from isodesign.sizing.nlp.program import NlpSizing
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

AFFINE_TOLERANCE = 1e-9
"""Relative agreement of the affine basis with a direct evaluation of the modified robot."""
NLP_CONVEX_TOLERANCE = 1e-5
"""The NLP without motor scaling and with fixed gears reproduces the convex optimum."""
BINDING_TOLERANCE = 1e-6
REQUIREMENTS = {"a_iso": 2.0, "b_iso": 5.0, "e_max": 0.5}
MOTOR_SPEED = 300.0
"""Motor speed limit of the speed-limit test [rad/s]."""


@pytest.fixture(scope="module")
def q(puma_q):
    return puma_q[:30]


def test_affine_basis_is_exact(puma, q):
    rng = np.random.default_rng(3)
    affine = affine_terms(puma, q)
    rotor = puma.rotor_inertias * rng.uniform(0.3, 3.0, 6)
    carried = np.concatenate([rng.uniform(0.0, 2.0, 5), [0.0]])
    pi = np.concatenate([puma.gear_ratios**2 * rotor, carried[:-1]])
    predicted = affine.at(pi)
    variant = sized_robot(
        puma, torque_bound=puma.torque_upper, rotor_inertia=rotor, carried_mass=carried
    )
    direct = operational_terms_pinocchio(variant, q)
    for name in ("reflected", "gravity", "velocity_forms"):
        expected, got = getattr(direct, name), getattr(predicted, name)
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(got - expected)) <= AFFINE_TOLERANCE * scale, name


def test_nlp_without_scaling_reproduces_convex(puma, q):
    base = {"requirements": REQUIREMENTS, "shared_motors": [[4, 5, 6]]}
    convex = size_design(SizingSpec.model_validate(base), puma, q)
    nlp_spec = {
        **base,
        "method": "nlp",
        "nlp": {"gear_ratio_range": [1, 1], "motors": {"scaling": False}},
    }
    nlp = size_design(SizingSpec.model_validate(nlp_spec), puma, q)
    assert convex.status == "optimal" and nlp.status == "optimal"
    np.testing.assert_allclose(nlp.torque_bound, convex.torque_bound, rtol=NLP_CONVEX_TOLERANCE)
    assert nlp.objective == pytest.approx(convex.objective, rel=NLP_CONVEX_TOLERANCE)
    np.testing.assert_array_equal(nlp.gear_ratio, puma.gear_ratios)


@pytest.mark.parametrize("objective", ["min_mass", "min_cost"])
def test_scaled_motors_verified_by_reanalysis(puma, q, objective):
    spec = SizingSpec.model_validate(
        {
            "requirements": REQUIREMENTS,
            "method": "nlp",
            "objective": objective,
            "nlp": {"gear_ratio_range": [0.2, 5.0], "motor_speed_max": MOTOR_SPEED},
        }
    )
    result = size_design(spec, puma, q)
    assert result.status == "optimal", result.message
    assert result.verification is not None and result.verification.met
    # The sized robot carries its motors: rotor inertias follow the family law.
    family = spec.nlp.motors
    motor = result.torque_bound / np.abs(result.gear_ratio)
    motor0 = puma.torque_upper / np.abs(puma.gear_ratios)
    np.testing.assert_allclose(
        result.rotor_inertia, family.rotor_inertia(motor, motor0, puma.rotor_inertias), rtol=1e-12
    )
    np.testing.assert_allclose(result.robot.rotor_inertias, result.rotor_inertia, rtol=1e-15)
    # Every joint not held by a range limit is binding somewhere.
    free = ~result.table["at_variable_limit"].to_numpy()
    assert np.all(result.binding_config_count[free] >= 1)
    # Joint speeds at the required operational speed stay within omega_max / |G|.
    reference = build_pinocchio_model(result.robot)
    for config in q:
        rows = np.linalg.norm(np.linalg.inv(reference.tool_jacobian(config)), axis=1)
        speed = REQUIREMENTS["e_max"] * rows * np.abs(result.gear_ratio)
        assert np.all(speed <= MOTOR_SPEED * (1 + 1e-9))


def test_unreachable_requirement_is_infeasible_with_joint_and_configuration(puma, q):
    spec = SizingSpec.model_validate(
        {
            "requirements": {"a_iso": 8.0, "b_iso": 40.0, "e_max": 0.5},
            "method": "nlp",
            "objective": "min_mass",
            "nlp": {"gear_ratio_range": [0.9, 1.1], "motor_torque_range": [0.1, 3.0]},
        }
    )
    result = size_design(spec, puma, q)
    assert result.status == "infeasible"
    assert result.robot is None
    assert 1 <= result.limiting_joint <= 6
    assert 0 <= result.limiting_config < len(q)
    assert f"joint {result.limiting_joint}" in result.message
    assert f"configuration {result.limiting_config} (q = [" in result.message
    assert "driven by " in result.message


def test_shared_motor_and_weights_in_the_nlp(puma, q):
    weights = [1.0, 1.0, 1.0, 0.25, 0.25, 0.25]
    spec = SizingSpec.model_validate(
        {
            "requirements": REQUIREMENTS,
            "method": "nlp",
            "objective": "min_mass",
            "shared_motors": [[4, 5, 6]],
            "velocity_weights": weights,
            "nlp": {"gear_ratio_range": [0.2, 5.0], "motor_speed_max": MOTOR_SPEED},
        }
    )
    result = size_design(spec, puma, q)
    assert result.status == "optimal", result.message
    motor = result.torque_bound / np.abs(result.gear_ratio)
    np.testing.assert_allclose(motor[3:], motor[3], rtol=1e-6)
    np.testing.assert_allclose(result.motor_mass[3:], result.motor_mass[3], rtol=1e-6)
    assert result.verification.met


def test_nlp_singular_configuration_is_infeasible(puma, q):
    singular = np.vstack([q[:4], [0.0, -0.3, 0.5, 0.0, 0.0, 0.0]])
    spec = SizingSpec.model_validate(
        {"requirements": REQUIREMENTS, "method": "nlp", "objective": "min_mass"}
    )
    result = size_design(spec, puma, singular)
    assert result.status == "infeasible"
    assert result.limiting_config == 4
    assert "singular" in result.message


def test_nlp_finds_a_design_where_present_gears_exceed_a_cap(puma, q):
    """A cap that makes the fixed-inertia LP infeasible can be met with other motors and gears."""
    convex = size_design(SizingSpec.model_validate({"requirements": REQUIREMENTS}), puma, q)
    caps = [float(0.8 * convex.torque_bound[0])] + [None] * 5
    capped = {"requirements": REQUIREMENTS, "caps": caps}
    assert size_design(SizingSpec.model_validate(capped), puma, q).status == "infeasible"
    spec = SizingSpec.model_validate(
        {
            **capped,
            "method": "nlp",
            "objective": "min_mass",
            "nlp": {"gear_ratio_range": [0.2, 5.0], "motor_speed_max": MOTOR_SPEED},
        }
    )
    result = size_design(spec, puma, q)
    assert result.status == "optimal", result.message
    assert result.torque_bound[0] <= caps[0] * (1 + 1e-9)
    assert result.verification.met


JOINT_1_UNREACHABLE = {"a_iso": 5.0, "b_iso": 20.0, "e_max": 0.0}
"""Requirements joint 1 cannot meet with gears of 0.5x..2x the PUMA's: its demand grows with its
reflected rotor inertia ``G^2 J(m) ~ m^(5/3.5)`` faster than its torque ``G m``."""


def _joint_1_unreachable() -> SizingSpec:
    return SizingSpec.model_validate(
        {
            "requirements": JOINT_1_UNREACHABLE,
            "method": "nlp",
            "objective": "min_mass",
            "nlp": {"gear_ratio_range": [0.5, 2.0]},
        }
    )


def test_infeasible_verdict_names_the_joint_no_design_can_satisfy(puma, q):
    """Regression: the verdict came from IPOPT's last, degenerate iterate (tiny motors, 'joint 5
    at configuration 21'); it must come from the design of least violation."""
    spec = _joint_1_unreachable()
    result = size_design(spec, puma, q, config_ids=100 + np.arange(q.shape[0]))
    assert result.status == "infeasible"
    assert result.limiting_joint == 1, result.message
    assert result.limiting_config is not None and result.limiting_config >= 100
    assert f"configuration {result.limiting_config} (q = [" in result.message
    assert "driven by " in result.message
    # Certificate: no joint-1 motor at any gear in the range meets joint 1's requirement (the
    # other motors at their smallest, which carry the least mass).
    nlp = NlpSizing(SizingProblem.from_spec(spec, puma, q), affine_terms(puma, q))
    lbx, ubx = nlp.variable_bounds()
    least = np.inf
    for gear in (0.5, 1.0, 2.0):
        for motor in np.geomspace(lbx[0], ubx[0], 120):
            x = np.concatenate([lbx[:6], np.full(6, gear)])
            x[0] = motor
            least = min(least, float(np.nanmax(nlp.exact(x)[0][:, 0])))
    assert least > 0.0
    assert result.manifest["max_relative_violation"] >= least * (1 - 1e-3)


def test_cut_loop_ends_optimal_and_feasible(puma, q):
    """Regression: eigenvector cuts stalled at ~1e-8 relative violation and the sizing ended
    'optimal_inaccurate' after every round; the restoring step finishes it feasible."""
    spec = SizingSpec.model_validate(
        {
            "requirements": {"a_iso": 3.0, "b_iso": 15.0, "e_max": 0.25},
            "method": "nlp",
            "objective": "min_mass",
            "nlp": {"gear_ratio_range": [0.5, 2.0]},
        }
    )
    result = size_design(spec, puma, q)
    assert result.status == "optimal", result.message
    assert result.manifest["max_relative_violation"] <= 0.0
    assert result.verification is not None and result.verification.met


def test_an_unproven_ipopt_failure_is_a_solver_error(puma, q, monkeypatch):
    """Without the per-joint proof, IPOPT's least-violation design is no verdict."""
    from isodesign.sizing.nlp import method as nlp_method
    from isodesign.sizing.nlp.proof import JointProof

    monkeypatch.setattr(
        nlp_method, "prove_joint", lambda nlp, joint, x: JointProof(joint + 1, False, 0, ())
    )
    spec = _joint_1_unreachable()
    result = size_design(spec, puma, q)
    assert result.status == "solver_error" and result.robot is None
    assert "not proven infeasible" in result.message
    assert result.manifest["proof"] is None


def test_the_per_joint_proof_never_refutes_a_feasible_joint(puma, q):
    """Soundness: where a design exists (the requirements the robot's own motors meet), no
    joint is 'proven' infeasible, whatever design seeds the bound."""
    from isodesign.sizing.nlp.proof import prove_joint

    spec = SizingSpec.model_validate(
        {
            "requirements": {"a_iso": 0.5, "b_iso": 2.0, "e_max": 0.1},
            "method": "nlp",
            "nlp": {"gear_ratio_range": [0.9, 1.1], "motor_torque_range": [0.5, 2.0]},
        }
    )
    nlp = NlpSizing(SizingProblem.from_spec(spec, puma, q), affine_terms(puma, q))
    assert np.nanmax(nlp.exact(np.ones(12))[0]) <= 0, "the robot itself meets these"
    for joint in range(6):
        proof = prove_joint(nlp, joint, np.full(12, 0.6))
        assert not proof.proven, joint
