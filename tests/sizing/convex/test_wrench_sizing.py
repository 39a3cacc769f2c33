"""Force and moment requirements in the sizing: the per-joint closed form from pinocchio's
Jacobian and gravity, the sized design re-analysed by the analysis layer, and the NLP."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from isodesign.analysis.loads.wrench import evaluate_wrench_map, wrench_capability
from isodesign.description.task import Task
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients, with_wrench
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.design import sized_robot
from isodesign.sizing.outcome.verify import verify_design
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

CLOSED_FORM_TOLERANCE = 1e-6
"""Relative agreement of the LP optimum with the per-joint closed form."""
REANALYSIS_TOLERANCE = 1e-9
"""Absolute slack [N] of the re-analysed force capability under the required one."""
FORCE, MOMENT = 40.0, 5.0


@pytest.fixture(scope="module")
def q(puma_q):
    return puma_q[:30]


def pinocchio_holding(robot, q, force, moment):
    """(N, n) ``|g_i| + F |J_v[:, i]| + M |J_w[:, i]|`` from pinocchio (world-aligned Jacobian)."""
    ref = build_pinocchio_model(robot)
    rows = []
    for config in q:
        jacobian = ref.tool_jacobian(config)
        gravity = np.array(pin.computeGeneralizedGravity(ref.model, ref.data, config))
        rows.append(
            np.abs(gravity)
            + force * np.linalg.norm(jacobian[:3], axis=0)
            + moment * np.linalg.norm(jacobian[3:], axis=0)
        )
    return np.array(rows)


def test_a_force_and_moment_alone_size_to_the_per_joint_closed_form(puma, q):
    levels = RequirementLevels(f=FORCE, m=MOMENT)
    coefficients = with_wrench(
        requirement_coefficients(evaluate_operational(puma, q)), puma, levels
    )
    sizing = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)
    solution = sizing.min_cost(levels)
    assert solution.status == "optimal"
    expected = np.max(pinocchio_holding(puma, q, FORCE, MOMENT), axis=0)
    np.testing.assert_allclose(solution.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE)
    lp = sizing.lp_min_cost(levels)  # the LP on the candidate rows, through Clarabel
    assert lp.status == "optimal" and lp.message == "minimum cost bounds found"  # not a fallback
    np.testing.assert_allclose(lp.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE)


def test_the_wrench_adds_its_constant_to_every_acceleration_row(puma, q):
    """With an acceleration too, each joint's bound is the largest of its rows, each row the
    acceleration's requirement plus the wrench's torque at that configuration."""
    moving = RequirementLevels(a=3.0, b=10.0, e=0.3)
    pushing = RequirementLevels(a=3.0, b=10.0, e=0.3, f=FORCE, m=MOMENT)
    coefficients = with_wrench(
        requirement_coefficients(evaluate_operational(puma, q)), puma, pushing
    )
    statics = pinocchio_holding(puma, q, FORCE, MOMENT) - pinocchio_holding(puma, q, 0.0, 0.0)
    expected = np.max(
        np.maximum(coefficients.required_upper(moving), coefficients.required_lower(moving))
        + statics,
        axis=0,
    )
    sizing = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)
    for solution in (sizing.min_cost(pushing), sizing.lp_min_cost(pushing)):
        assert solution.status == "optimal"
        np.testing.assert_allclose(solution.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE)


def test_the_sized_design_reanalysed_holds_the_force_and_is_tight(puma, q):
    spec = SizingSpec.model_validate({"requirements": {"a_iso": 2.0, "f_iso": FORCE}})
    result = size_design(spec, puma, q)
    assert result.status == "optimal" and result.verification is not None
    assert result.verification.met and result.verification.rows_margin is not None
    capability = wrench_capability(
        evaluate_wrench_map(result.robot, q), result.robot.torque_lower, result.robot.torque_upper
    )
    assert np.min(capability.f_iso) >= FORCE - REANALYSIS_TOLERANCE
    tight = sized_robot(puma, torque_bound=result.torque_bound * (1 - 1e-4))
    assert not verify_design(tight, q, RequirementLevels(a=2.0, f=FORCE)).met


def test_the_nlp_meets_the_force_and_without_scaling_reproduces_the_convex_optimum(puma, q):
    base = {"requirements": {"a_iso": 2.0, "f_iso": FORCE, "m_iso": MOMENT}}
    convex = size_design(SizingSpec.model_validate(base), puma, q)
    nlp_spec = {
        **base,
        "method": "nlp",
        "nlp": {"gear_ratio_range": [1, 1], "motors": {"scaling": False}},
    }
    nlp = size_design(SizingSpec.model_validate(nlp_spec), puma, q)
    assert convex.status == "optimal" and nlp.status == "optimal", nlp.message
    np.testing.assert_allclose(nlp.torque_bound, convex.torque_bound, rtol=1e-5)
    assert nlp.verification is not None and nlp.verification.met


def test_a_moment_on_a_position_task_names_its_key(puma, q):
    position = puma.with_task(Task(("vx", "vy", "vz")))
    levels = RequirementLevels(m=MOMENT)
    with pytest.raises(ConfigError, match="m_iso") as error:
        with_wrench(requirement_coefficients(evaluate_operational(puma, q)), position, levels)
    assert error.value.key == "sizing.requirements.m_iso"


def test_a_negative_force_is_rejected():
    with pytest.raises(ConfigError, match="requirement f"):
        RequirementLevels(f=-1.0)


@pytest.fixture(scope="module")
def arm7():
    from robot_support import random_arm

    return random_arm(20261216, dof=7, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81))


def facet_sizing(robot, q, levels):
    from isodesign.sizing.coefficients import sizing_faces
    from isodesign.sizing.convex.facets import FacetSizing

    coefficients = with_wrench(requirement_coefficients(sizing_faces(robot, q)), robot, levels)
    return FacetSizing(coefficients, gear_ratios=robot.gear_ratios, baseline=robot.torque_upper)


@pytest.mark.parametrize("task", [None, ("vx", "vy", "vz")])
def test_a_force_alone_sizes_a_redundant_arm_to_its_holding_rows(arm7, task):
    """The holding rows imply every face row when only a wrench is asked (triangle
    inequality), so the optimum is each joint's largest holding torque."""
    robot = arm7 if task is None else arm7.with_task(Task(task))
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, size=(25, robot.dof))
    moment = MOMENT if robot.task.angular_rows else 0.0
    levels = RequirementLevels(f=FORCE, m=moment)
    solution = facet_sizing(robot, q, levels).min_cost(levels)
    assert solution.status == "optimal"
    expected = np.max(pinocchio_holding(robot, q, FORCE, moment), axis=0)
    np.testing.assert_allclose(solution.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE)


@pytest.mark.parametrize("task", [None, ("vx", "vy", "vz")])
def test_a_redundant_design_for_a_push_while_accelerating_is_verified_and_tight(arm7, task):
    robot = arm7 if task is None else arm7.with_task(Task(task))
    q = np.random.default_rng(8).uniform(-np.pi, np.pi, size=(25, robot.dof))
    levels = RequirementLevels(a=3.0, e=0.3, f=FORCE)
    solution = facet_sizing(robot, q, levels).min_cost(levels)
    assert solution.status == "optimal"
    design = sized_robot(robot, torque_bound=solution.torque_bound)
    check = verify_design(design, q, levels)
    assert check.met and check.rows_margin is not None
    assert np.nanmin(check.rows_margin) == pytest.approx(0.0, abs=1e-6)
    tight = sized_robot(robot, torque_bound=solution.torque_bound * (1 - 1e-4))
    assert not verify_design(tight, q, levels).met
