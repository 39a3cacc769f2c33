"""Actuator sizing: convex (cvxpy + Clarabel) and nonlinear (CasADi + IPOPT) optimisation of
torque bounds, motors and gear ratios against isotropic-acceleration requirements.

Names are imported lazily, so validating a study's ``sizing:`` block (``isodesign.sizing.spec``)
does not pay for importing cvxpy and CasADi.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_EXPORTS = {
    "ConvexSizing": "isodesign.sizing.convex",
    "ConvexSolution": "isodesign.sizing.convex",
    "RequirementCoefficients": "isodesign.sizing.requirements",
    "RequirementLevels": "isodesign.sizing.requirements",
    "requirement_coefficients": "isodesign.sizing.requirements",
    "SizingResult": "isodesign.sizing.result",
    "write_sizing_table": "isodesign.sizing.result",
    "write_sizing_tables": "isodesign.sizing.result",
    "size_design": "isodesign.sizing.run",
    "SizingSpec": "isodesign.sizing.spec",
    "Verification": "isodesign.sizing.verify",
    "verify_design": "isodesign.sizing.verify",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'isodesign.sizing' has no attribute {name!r}")
    return getattr(import_module(_EXPORTS[name]), name)
