"""The sized link masses and the motor masses they carry are shown, with the assumption, and
recomputed by hand: the Budinger power law, and pinocchio on the robot rebuilt from the table."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.nlp.motors import MAX_MOTOR_SHARE
from isodesign.sizing.outcome.summary_text import markdown_lines, terminal_lines
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

REQUIREMENTS = {"a_iso": 2.0, "b_iso": 5.0, "e_max": 0.5}


@pytest.fixture(scope="module")
def q(puma_q):
    return puma_q[:10]


@pytest.fixture(scope="module")
def nlp_result(puma, q):
    spec = SizingSpec.model_validate(
        {"requirements": REQUIREMENTS, "method": "nlp", "objective": "min_mass"}
    )
    result = size_design(spec, puma, q)
    assert result.found, result.message
    return result


def test_nlp_link_masses_follow_the_power_law_by_hand(puma, nlp_result):
    recorded = np.array([joint.inertial.mass for joint in puma.joints])
    # M(T) = 1.2 kg * (T / 1 N*m)^(3/3.5) at the motor side; the link data include the present
    # motor, so motor i+1 riding on link i changes it by M(T) - M(T_0)
    motor = nlp_result.torque_bound / np.abs(nlp_result.gear_ratio)
    motor0 = puma.torque_upper / np.abs(puma.gear_ratios)
    added = 1.2 * motor ** (3 / 3.5) - 1.2 * motor0 ** (3 / 3.5)
    carried = np.append(added[1:], 0.0)
    table = nlp_result.table
    np.testing.assert_allclose(table["carried_mass [kg]"], carried, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(table["link_mass [kg]"], recorded + carried, rtol=1e-9)
    assert np.all(table["link_mass [kg]"] >= (1 - MAX_MOTOR_SHARE) * recorded * (1 - 1e-9))
    assert np.any(np.abs(carried) > 1e-3), "the test needs motors that change the links"


def test_the_sized_robot_has_the_table_link_masses_in_pinocchio(puma, q, nlp_result):
    """Rebuild the links by hand (point mass at joint i+1's origin) and compare pinocchio's
    gravity torques of that robot with the re-analysed design's."""
    carried = nlp_result.table["carried_mass [kg]"].to_numpy()
    model = build_pinocchio_model(puma).model
    for i in range(puma.dof - 1):
        origin = puma.joints[i + 1].placement[:3, 3]
        point = pin.Inertia(carried[i], np.array(origin), np.zeros((3, 3)))
        model.inertias[i + 1] = model.inertias[i + 1] + point
    sized = build_pinocchio_model(nlp_result.robot).model
    masses = [model.inertias[i + 1].mass for i in range(puma.dof)]
    np.testing.assert_allclose(nlp_result.table["link_mass [kg]"], masses, rtol=1e-12)
    by_hand, data = [], model.createData()
    design, sized_data = [], sized.createData()
    for config in q:
        by_hand.append(pin.computeGeneralizedGravity(model, data, config).copy())
        design.append(pin.computeGeneralizedGravity(sized, sized_data, config).copy())
    np.testing.assert_allclose(design, by_hand, rtol=1e-9, atol=1e-9)


def test_nlp_outputs_show_the_link_masses(nlp_result):
    terminal = "\n".join(terminal_lines(nlp_result))
    assert "link mass [kg]" in terminal and "carried [kg]" in terminal
    assert f"at most {MAX_MOTOR_SHARE:.0%} of the link's recorded mass" in terminal
    markdown = "\n".join(markdown_lines(nlp_result))
    assert "link mass [kg]" in markdown and "Link masses: link i carries motor i+1" in markdown
    assert {"link_mass [kg]", "carried_mass [kg]"} <= set(nlp_result.table.columns)


def test_convex_keeps_the_robot_link_masses_and_says_so(puma, q):
    result = size_design(SizingSpec.model_validate({"requirements": REQUIREMENTS}), puma, q)
    recorded = np.array([joint.inertial.mass for joint in puma.joints])
    np.testing.assert_array_equal(result.table["link_mass [kg]"], recorded)
    np.testing.assert_array_equal(result.table["carried_mass [kg]"], np.zeros(puma.dof))
    assert "the robot's own link masses" in "\n".join(terminal_lines(result))
