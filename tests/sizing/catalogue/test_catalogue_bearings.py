"""The BOM's output-bearing checks against pinocchio: the largest axial force, radial force and
tilting moment at rest with the payload over the configurations are those of ``pin.rnea``'s
joint forces ``data.f`` on the selected robot; the limits come from the catalogue row, the
margins are ``limit / load - 1``, and the checks are reported only (they never bind or change
the choice)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from catalogue_support import HEADER, RATED_SHARE, nominal_requirement, write_catalogue
from conftest import regular_configurations

from isodesign.description.robot import Payload, RobotDescription
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.catalogue.bom import bom_text
from isodesign.sizing.catalogue.parts import LARGE_MOTOR_SPEED, load_actuators
from isodesign.sizing.problem import requirement_levels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

AGREEMENT = 1e-9
"""Agreement with pinocchio relative to the load [-]."""
BEARING_HEADER = ["max_axial_load [N]", "max_radial_load [N]", "max_tilting_moment [N*m]"]
LIMITS = (2000.0, 2000.0, 500.0)
"""Each joint's bearing limits [N, N, N*m], above every load here but joint 2's tilting one,
which the test sets at half its load."""

pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")


def spec_of(path, dof: int = 6) -> SizingSpec:
    """A catalogue selection of joint j's own two parts ``Jj-0``, ``Jj-1``."""
    allowed = {j: [f"J{j}-0", f"J{j}-1"] for j in range(1, dof + 1)}
    return SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": str(path),
            "objective": "min_mass",
            "requirements": {"a_iso": 2.0, "b_iso": 8.0, "e_max": 0.5},
            "allowed": allowed,
        }
    )


def catalogue(path, robot: RobotDescription, q, bearings: bool, tilting_2: float = 1.0):
    """Two parts per joint (just above and well above the requirement); with ``bearings`` the
    bearing columns, every joint at :data:`LIMITS` but joint 2 at a ``tilting_2`` N*m tilt."""
    need = nominal_requirement(robot, q, requirement_levels(spec_of(path)))
    rows = []
    for j in range(robot.dof):
        ratio = abs(float(robot.gear_ratios[j]))
        for k, (factor, mass) in enumerate(((1.05, 0.5), (3.0, 2.0))):
            limits = [LIMITS[0], LIMITS[1], tilting_2 if j == 1 else LIMITS[2]]
            rows.append([
                f"J{j + 1}-{k}", "test", need[j] * factor, RATED_SHARE * need[j] * factor,
                LARGE_MOTOR_SPEED / ratio, ratio, robot.rotor_inertias[j], mass, 1.0,
                "bearing test part", *(limits if bearings else []),
            ])  # fmt: skip
    header = HEADER + (BEARING_HEADER if bearings else [])
    return write_catalogue(path, rows, header)


def pinocchio_worst(robot: RobotDescription, q: np.ndarray) -> np.ndarray:
    """(3, n) the largest |axial force|, radial force and tilting moment over ``q`` at rest,
    from pinocchio's ``data.f`` (joint frame, moment about the joint's origin)."""
    reference = build_pinocchio_model(robot)
    model, data = reference.model, reference.data
    axes = np.array([j.axis for j in robot.joints])
    rest = np.zeros(robot.dof)
    worst = np.zeros((3, robot.dof))
    for config in q:
        pin.rnea(model, data, config, rest, rest)
        forces = np.array([data.f[i].linear for i in range(1, model.njoints)])
        moments = np.array([data.f[i].angular for i in range(1, model.njoints)])
        axial = np.einsum("ik,ik->i", forces, axes)
        radial = np.linalg.norm(forces - axial[:, None] * axes, axis=1)
        along = np.einsum("ik,ik->i", moments, axes)
        tilting = np.linalg.norm(moments - along[:, None] * axes, axis=1)
        worst = np.maximum(worst, np.stack([np.abs(axial), radial, tilting]))
    return worst


def test_bom_bearing_loads_are_pinocchios_and_only_reported(puma, tmp_path) -> None:
    robot = puma.with_payload(Payload(2.0, np.diag([4e-3, 5e-3, 6e-3])))
    q = regular_configurations(robot, 10, seed=21)
    ids = 100 + np.arange(len(q))
    plain = size_design(
        spec_of(catalogue(tmp_path / "plain.csv", robot, q, bearings=False)), robot, q
    )
    # joint 2's bearing rated for half the tilting moment it carries
    tilting_2 = 0.5 * float(plain.tables["bom"]["tilting_required [N*m]"].iloc[1])
    with_limits = catalogue(tmp_path / "bearings.csv", robot, q, True, tilting_2)
    assert load_actuators(with_limits).parts[0].max_tilting_moment == LIMITS[2]
    result = size_design(spec_of(with_limits), robot, q, config_ids=ids)
    assert result.status == "optimal" and result.robot is not None
    assert result.robot.payload is not None and result.robot.payload.mass == 2.0
    bom, other = result.tables["bom"], plain.tables["bom"]
    # reported only: the same choice and the same binding checks, overloaded or not
    assert list(bom["part"]) == list(other["part"])
    assert list(bom["binding"]) == list(other["binding"])
    worst = pinocchio_worst(result.robot, q)
    for (prefix, unit), limit, expected in zip(
        (("axial", "N"), ("radial", "N"), ("tilting", "N*m")), BEARING_HEADER, worst, strict=True
    ):
        load = bom[f"{prefix}_required [{unit}]"].to_numpy(float)
        assert load == pytest.approx(expected, rel=AGREEMENT, abs=AGREEMENT * expected.max())
        assert np.all(other[f"{prefix}_required [{unit}]"].to_numpy(float) == load)
        assert np.all(np.isnan(other[f"{prefix}_margin [-]"].to_numpy(float)))
        have = bom[limit].to_numpy(float)
        margin = bom[f"{prefix}_margin [-]"].to_numpy(float)
        # no margin where nothing is carried (no axial force on a horizontal axis at rest)
        carried = expected > 1e-9 * expected.max()
        assert np.all(np.isnan(margin[~carried])) and np.all(load[~carried] == 0.0)
        assert margin[carried] == pytest.approx(have[carried] / expected[carried] - 1.0, rel=1e-9)
        # the configuration named is one where pinocchio's load reaches the worst
        for j, config_id in enumerate(bom[f"{prefix}_config"]):
            at = pinocchio_worst(result.robot, q[[int(config_id) - 100]])
            if carried[j]:
                assert at[BEARING_HEADER.index(limit), j] == pytest.approx(expected[j])
    tilting = bom["tilting_margin [-]"].to_numpy(float)
    assert tilting[1] < 0.0 and np.all(np.delete(tilting, 1) > 0.0)  # joint 2's limit is low
    text = bom_text(bom, result.manifest)
    assert "tilting load/limit [N*m]" in text
    assert "output bearing above its limit at rest (joint 2 tilting" in text
    assert "output bearing" not in bom_text(other, plain.manifest)
