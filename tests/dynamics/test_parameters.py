"""The design-parameter layout."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.description.robot import Payload, RobotDescription
from isodesign.dynamics.parameters import GROUPS, DesignParameters, nominal_parameters
from isodesign.errors import ConfigError


def test_groups_tile_the_vector() -> None:
    layout = DesignParameters(6)
    covered = np.concatenate([np.arange(layout.size)[layout.group(g)] for g in GROUPS])
    np.testing.assert_array_equal(covered, np.arange(25))
    assert layout.names[0] == "rotor_inertia[1]" and layout.names[-1] == "payload_mass"
    assert len(layout.names) == layout.size


def test_nominal_parameters(arm: RobotDescription) -> None:
    layout = DesignParameters(arm.dof)
    p = nominal_parameters(arm.with_payload(Payload(2.0)))
    np.testing.assert_array_equal(p[layout.rotor_inertia], arm.rotor_inertias)
    np.testing.assert_array_equal(p[layout.gear_ratio], arm.gear_ratios)
    np.testing.assert_array_equal(p[layout.link_mass], [j.inertial.mass for j in arm.joints])
    np.testing.assert_array_equal(p[layout.carried_mass], np.zeros(arm.dof))
    assert p[layout.payload_mass][0] == 2.0
    assert nominal_parameters(arm)[layout.payload_mass][0] == 0.0


def test_check_rejects_a_wrong_length() -> None:
    with pytest.raises(ConfigError, match="13 entries are needed"):
        DesignParameters(3).check(np.zeros(12))


def test_unknown_group() -> None:
    with pytest.raises(ConfigError, match="unknown design-parameter group"):
        DesignParameters(3).group("motor_mass")


def test_check_rejects_non_finite_values() -> None:
    p = np.ones(13)
    p[5] = np.nan
    with pytest.raises(ConfigError, match=r"must be finite: gear_ratio\[3\]"):
        DesignParameters(3).check(p)
