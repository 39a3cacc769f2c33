"""Actuator sizing: convex (cvxpy + Clarabel) and nonlinear (CasADi + IPOPT) optimisation of
torque bounds, motors and gear ratios against isotropic-acceleration requirements.

Where things are: ``spec`` (the ``sizing:`` block), ``objectives`` (the table of methods, with
the arms each serves, and of objectives: add one there), ``problem`` (the block applied to a
robot), ``requirements`` and ``rows`` (the per-configuration torque rows and those that can
bind), ``convex`` / ``facets`` (faces coupling joints) / ``clarabel`` (the solver) /
``convex_method``, ``affine`` (terms affine in the drive parameters) / ``nlp`` / ``nlp_method``,
``catalogue`` (exact selection of catalogue drives) (the methods), ``solution`` (one solve's
outcome), ``result`` (re-verified result, ``verify``), ``table`` (``sizing.csv``), ``run`` (the
entry point).

Names are imported lazily, so validating a study's ``sizing:`` block (``isodesign.sizing.spec``)
does not pay for importing cvxpy and CasADi.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "ConvexSizing": "convex",
    "ConvexSolution": "solution",
    "METHODS": "objectives",
    "OBJECTIVES": "objectives",
    "RequirementCoefficients": "requirements",
    "RequirementLevels": "requirements",
    "requirement_coefficients": "requirements",
    "SizingProblem": "problem",
    "SizingResult": "result",
    "write_sizing_tables": "table",
    "size_design": "run",
    "SizingSpec": "spec",
    "Verification": "verify",
    "verify_design": "verify",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
