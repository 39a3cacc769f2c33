"""Actuator sizing: convex (cvxpy + Clarabel) and nonlinear (CasADi + IPOPT) optimisation of
torque bounds, motors and gear ratios against isotropic-acceleration requirements.

Names are imported lazily, so validating a study's ``sizing:`` block (``isodesign.sizing.spec``)
does not pay for importing cvxpy and CasADi.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "ConvexSizing": "convex",
    "ConvexSolution": "convex",
    "RequirementCoefficients": "requirements",
    "RequirementLevels": "requirements",
    "requirement_coefficients": "requirements",
    "SizingResult": "result",
    "write_sizing_table": "result",
    "write_sizing_tables": "result",
    "size_design": "run",
    "SizingSpec": "spec",
    "Verification": "verify",
    "verify_design": "verify",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
