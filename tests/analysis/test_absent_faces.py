"""Absent faces: a subset of B's columns that spans too little is no face of the zonotope.

On the Panda with q2 = q3 = 0 the axes of joints 1 and 3 coincide, so every subset holding
both columns is degenerate: its normal and coupling are zero and so is its support. Such a
face limits nothing; the analysis must say so without dividing zero by zero.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_redundant import pinocchio_terms

from isodesign.analysis.ab_curve import ab_curve
from isodesign.analysis.faces import evaluate_faces
from isodesign.analysis.isotropy import isotropy_from_normalised, velocity_extremes
from isodesign.analysis.normalise import normalise
from isodesign.analysis.surface import isotropic_surface
from isodesign.description import load_robot
from isodesign.description.task import Task, parse_task

pytestmark = pytest.mark.filterwarnings(
    "error::RuntimeWarning", "ignore:Importing from numpy.matlib:PendingDeprecationWarning"
)

ALIGNED = np.array([0.0, 0.0, 0.0, -np.pi / 2, 0.0, np.pi / 2, np.pi / 4])
"""The Panda's ready pose with q2 = 0: joints 1 and 3 turn about one axis [rad]."""
NEARBY = 1e-6
"""A q2 offset [rad] that separates the two axes: every face present."""
AGREEMENT = 1e-6
"""Relative agreement with pycapacity [-]."""


@pytest.fixture(scope="module")
def panda():
    return load_robot("panda")


@pytest.mark.parametrize("task", [Task(), parse_task("vx,vy,vz")], ids=str)
def test_absent_faces_limit_nothing_and_warn_nothing(panda, task: Task) -> None:
    step = NEARBY * np.eye(7)[1]
    q = np.vstack([ALIGNED, ALIGNED + step, ALIGNED - step])
    norm = normalise(evaluate_faces(panda, q, task), panda.torque_lower, panda.torque_upper)
    absent = norm.support[0] == 0.0
    if task.is_full:  # the subsets holding columns 1 and 3: ten of 21
        assert absent.sum() == 10 and not np.any(norm.support[1:] == 0.0)
    upper, lower = velocity_extremes(norm)
    assert np.all(upper[0, absent] == 0.0) and np.all(lower[0, absent] == 0.0)
    assert np.all(np.isfinite(norm.velocity_forms))
    iso = isotropy_from_normalised(norm)
    assert np.all(iso.status == "ok")
    # the aligned configuration is the limit of its neighbours, where every face is present
    for value in (iso.a_iso, iso.b_iso, iso.e_max):
        if np.isnan(value[0]):
            assert task.angular_rows == () and np.all(np.isnan(value))
            continue
        assert np.isfinite(value[0])
        assert value[1:] == pytest.approx([value[0]] * 2, rel=1e-4)
    surface = isotropic_surface(norm, 0)
    assert surface.e_max == iso.e_max[0]
    assert float(surface.a_e_curve.value_at(surface.e_max)) == pytest.approx(0.0, abs=1e-12)
    ab_curve(norm, 0, speed=0.5 * iso.e_max[0])


def test_isotropic_accelerations_with_absent_faces_agree_with_pycapacity(panda) -> None:
    from pycapacity.robot import acceleration_polytope

    _, gravity, jacobian, mass = pinocchio_terms(panda, ALIGNED, Task())
    polytope = acceleration_polytope(
        jacobian, mass, panda.torque_upper, panda.torque_lower, t_bias=gravity
    )
    norm = normalise(
        evaluate_faces(panda, ALIGNED[None], Task()), panda.torque_lower, panda.torque_upper
    )
    iso = isotropy_from_normalised(norm)
    for rows, value in (((0, 1, 2), iso.a_iso[0]), ((3, 4, 5), iso.b_iso[0])):
        reach = np.linalg.norm(polytope.H[:, list(rows)], axis=1)
        used = reach > 1e-12 * reach.max()
        assert value == pytest.approx(
            np.min(np.ravel(polytope.d)[used] / reach[used]), rel=AGREEMENT
        )
