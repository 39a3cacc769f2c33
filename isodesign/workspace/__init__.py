"""Cartesian workspaces: a region of target points, a tool orientation, and the joint
configurations that reach them by inverse kinematics (``spec`` the schema, ``regions`` the
sampling, ``orientation`` the tool goal, ``kinematics`` the batched forward kinematics, ``ik``
the damped least squares, ``solutions`` the distinct solutions, ``solve`` the whole step,
``result`` what it returns).

Names are re-exported lazily, so validating a study does not import the solver.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "WorkspaceConfigurations": "spec",
    "parse_workspace": "spec",
    "WorkspaceSolutions": "result",
    "solve_workspace": "solve",
    "workspace_targets": "solve",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
