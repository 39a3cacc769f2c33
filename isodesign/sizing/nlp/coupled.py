"""The NLP for an arm whose faces couple joints: a redundant arm, or a task with fewer components.

The same variables, objective, caps, outer loop and restoration as
:class:`~isodesign.sizing.nlp.program.NlpSizing`; what changes is the rows. There is one row
pair per configuration and *face* of the zonotope (not per joint), written in closed form in
the drive parameters by :class:`~isodesign.sizing.nlp.face_rows.FaceRows` — exact, so one NLP
(with its eigenvector cuts and active set, as for a non-redundant arm) solves the problem. The
exact check of every round is the analysis's own: the faces of the sized design
(:func:`~isodesign.analysis.faces.task_faces` on the joint-space terms at the design's ``pi``).
The joint speeds of ``J_bar`` move with the inertias too: they are rows at every configuration,
``|G_i| e |(J_bar W^-1/2)_i| <= omega_max,i``, when a motor speed limit is known. A force or
moment requirement is not served (its holding rows are not written here).
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from isodesign.analysis.faces import task_faces
from isodesign.arrays import FloatArray
from isodesign.dynamics.operational import task_inverse
from isodesign.errors import ConfigError
from isodesign.sizing.catalogue.coupled_rows import joint_space_basis
from isodesign.sizing.coefficients import requirement_coefficients
from isodesign.sizing.nlp.face_rows import SMOOTH_ABS, FaceRows
from isodesign.sizing.nlp.program import ACTIVE_BAND, NlpSizing, _Rows
from isodesign.sizing.problem import SizingProblem

DEGENERATE = 1e-8
"""A face whose coupling is below this times the largest of its configuration's is left out
(its normal is rounding: the null space of ``B`` has no component on its joints) [-]."""


class CoupledNlpSizing(NlpSizing):
    """The NLP over the faces of a coupled arm (see the module docstring)."""

    def __init__(self, problem: SizingProblem):
        robot, levels = problem.robot, problem.levels
        if levels.wrench:
            raise ConfigError(
                "method nlp does not size a redundant arm or a reduced task for a force or "
                "moment (use method: convex)",
                key="sizing.requirements",
            )
        n = robot.dof
        self._motors(problem)
        self.basis = joint_space_basis(robot, problem.q)
        self.faces = FaceRows(self.basis, robot.task, self.weights)
        self.row_groups = len(self.faces.subsets)
        start = self._faces(np.concatenate([self.gear0**2 * self.rotor0, np.zeros(n - 1)]))
        self.singular = start.singular
        self.speed = problem.motor_speed_limits()
        self.speed_rows = levels.e > 0 and bool(np.any(np.isfinite(self.speed)))
        self.joint_speed_limited = np.zeros(n, bool)
        none = np.zeros(0, int)
        self.candidates = (none, none, none)

    def _faces(self, pi: FloatArray):
        return task_faces(self.basis.at(np.asarray(pi)[None]), self.robot.task)

    def joint_speeds(self, x: FloatArray) -> FloatArray:
        """(n,) the largest motor speed [rad/s] the operational speed needs at ``x``."""
        js = self.basis.at(self.pi(x)[None])
        regular = ~self.singular
        if self.levels.e == 0 or not np.any(regular):
            return np.zeros(self.robot.dof)
        jt = js.jacobian[regular][:, list(self.robot.task.rows)]
        jbar = task_inverse(jt, js.mass_matrix[regular]).joint_velocity
        rows = np.linalg.norm(jbar * self.faces.form_scale, axis=-1)
        _, gear, _, _, _ = self.design(x)
        return gear * self.levels.e * np.max(rows, axis=0)

    def exact(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(N, F, 2) relative violations of each face pair (the rows' orientation), and the
        extreme eigenvectors (N, F, m) of ``Q`` for the two sides; absent faces: ``-inf``."""
        faces = self._faces(self.pi(x))
        coefficients = requirement_coefficients(faces, self.weights)
        _, _, tau, _, _ = self.design(x)
        assert coefficients.coupling is not None
        offered = np.abs(coefficients.coupling) @ tau
        absent = ~np.any(coefficients.coupling, axis=-1) & ~faces.singular[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            violation = np.stack(
                [
                    (coefficients.required_upper(self.levels) - offered) / offered,
                    (coefficients.required_lower(self.levels) - offered) / offered,
                ],
                axis=-1,
            )
        mass = np.where(
            faces.singular[:, None, None], 0.0, self.basis.at(self.pi(x)[None]).mass_matrix
        )
        mine = self.faces.couplings(mass)
        flip = np.einsum("nfk,nfk->nf", mine, np.nan_to_num(coefficients.coupling)) < 0
        violation = np.where(flip[..., None], violation[..., ::-1], violation)
        self.scale = np.max(np.abs(mine), axis=-1)
        # a face whose coupling is rounding (the null space misses those joints) is absent too
        largest = np.max(self.scale, axis=-1, keepdims=True)
        self.scale = np.where(self.scale > DEGENERATE * largest, self.scale, 0.0)
        violation[absent | (self.scale == 0.0) & ~faces.singular[:, None]] = -np.inf
        forms = faces.weighted_forms(self.weights)
        m = forms.shape[-1]
        upper = np.zeros(forms.shape[:3])
        lower = np.zeros(forms.shape[:3])
        regular = ~faces.singular
        symmetric = np.nan_to_num(0.5 * (forms[regular] + np.swapaxes(forms[regular], -1, -2)))
        _, vectors = np.linalg.eigh(symmetric)
        big, small = vectors[..., :, m - 1], vectors[..., :, 0]
        flipped = flip[regular][..., None]
        upper[regular] = np.where(flipped, small, big)
        lower[regular] = np.where(flipped, big, small)
        return violation, upper, lower

    def _per_joint(self, violation: FloatArray) -> FloatArray:
        """(n,) each joint's largest violation over the faces that saturate it."""
        per_face = np.max(np.where(np.isfinite(violation), violation, -np.inf), axis=(0, 2))
        out = np.full(self.robot.dof, -1.0)  # a joint no face saturates: nothing to raise
        for f, subset in enumerate(self.faces.subsets):
            out[list(subset)] = np.maximum(out[list(subset)], per_face[f])
        return out

    def _grow(
        self, rows: _Rows, violation: FloatArray, upper: FloatArray, lower: FloatArray
    ) -> None:
        finite = np.isfinite(violation)
        near = finite & (violation >= -ACTIVE_BAND)
        masked = np.where(finite, violation, -np.inf)
        for f in range(violation.shape[1]):
            for side in range(2):
                column = masked[:, f, side]
                if np.any(np.isfinite(column)):
                    near[int(np.argmax(column)), f, side] = True
        for k, f, side in zip(*np.nonzero(near), strict=True):
            cut = upper[k, f] if side == 0 else lower[k, f]
            rows.add((int(k), int(f), int(side)), cut if self.levels.e > 0 else None)

    def _design_rows(self, rows: _Rows, x, s, tau) -> list:
        """The face rows ``s_f - demand / support + 1 >= 0`` of the active set (and each cut
        with its velocity term), and the joint-speed rows."""
        pi = self.pi(x)
        e2 = self.levels.e2
        terms: list[Any] = []
        by_config: dict[int, list[tuple[int, int]]] = {}
        for k, f, side in rows.cuts:
            by_config.setdefault(k, []).append((f, side))
        speeds = set(np.flatnonzero(~self.singular).tolist()) if self.speed_rows else set()
        for k in sorted(set(by_config) | speeds):
            shared = self.faces.configuration(k, pi)
            gamma = self.faces.christoffel(k, pi) if e2 > 0 else None
            built: dict[int, dict] = {}
            for f, side in by_config.get(k, []):
                if not self.scale[k, f] > 0:  # the face vanished at this design: not binding
                    continue
                face = built.setdefault(f, self.faces.face(k, f, shared))
                sign = 1.0 if side == 0 else -1.0
                eps = SMOOTH_ABS * float(self.scale[k, f])
                support = self.faces.support(face, tau, eps)
                demand = self.faces.demand(face, self.levels, sign)
                terms.append(s[f] - demand / support + 1.0)
                for u in rows.cuts[(k, f, side)]:
                    value = self.faces.velocity(k, face, shared, gamma, u)
                    terms.append(s[f] - (demand + e2 * sign * value) / support + 1.0)
            if k in speeds:
                terms.append(self._speed_row(shared["jbar"], x))
        return [ca.vertcat(*terms)] if terms else []

    def _speed_row(self, jbar, x):
        """``1 - (|G_i| e |(J_bar W^-1/2)_i| / omega_i)^2 >= 0`` for joints with a limit."""
        limited = np.flatnonzero(np.isfinite(self.speed))
        _, gear, _, _, _ = self.design(x)
        rows = jbar @ ca.DM(np.diag(self.faces.form_scale))
        speed2 = ca.sum2(rows**2) * self.levels.e2 * gear**2
        return 1.0 - speed2[limited.tolist()] / ca.DM(self.speed[limited] ** 2)

    def restore(self, x: FloatArray) -> FloatArray | None:
        """:meth:`NlpSizing.restore`, each joint raised by its faces' largest violation."""
        return self._restore(x, self._per_joint)

    def diagnose(self, x: FloatArray) -> tuple[int, int, str]:
        """The most violated face at ``x`` (its first joint and configuration), and a message."""
        violation, _, _ = self.exact(x)
        masked = np.where(np.isfinite(violation), violation, -np.inf)
        row, face, _ = (int(i) for i in np.unravel_index(int(np.argmax(masked)), masked.shape))
        joints = self.faces.subsets[face]
        label = "+".join(str(j + 1) for j in joints)
        config = int(self.config_ids[row])
        return (
            joints[0] + 1,
            config,
            f"IPOPT found no feasible design; at its last design the face of joints {label} at "
            f"configuration {config} is the most violated ({float(masked[row, face].max()):.3g} "
            "relative)",
        )
