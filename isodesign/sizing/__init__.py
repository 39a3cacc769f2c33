"""Actuator sizing: convex (cvxpy + Clarabel) and nonlinear (CasADi + IPOPT) optimisation of
torque bounds, motors and gear ratios, and exact selection of catalogue drives, against
isotropic-acceleration requirements.

Package map:

- :mod:`~isodesign.sizing.run`: the entry point (:func:`size_design`), dispatching on
  ``sizing.method``.
- :mod:`~isodesign.sizing.sizing_block`: the study's ``sizing:`` block, validated.
- :mod:`~isodesign.sizing.objectives`: the table of methods (with the arms each serves) and of
  objectives: add one there.
- :mod:`~isodesign.sizing.contracts`: what a registered method entry and each method's
  objective forms must be (protocols).
- :mod:`~isodesign.sizing.problem`: the block applied to a robot and its configurations.
- :mod:`~isodesign.sizing.coefficients`: the per-configuration required-torque coefficients
  and the requirement levels ``(a, b, e)``.
- :mod:`~isodesign.sizing.candidate_rows`: the requirement rows that can bind (per-joint
  envelope) and the violated rows added back.
- :mod:`~isodesign.sizing.affine`: operational terms affine in the drive parameters (the NLP
  and the catalogue search).
- :mod:`~isodesign.sizing.design`: a sized design applied to a robot description.
- :mod:`~isodesign.sizing.convex`: the convex method (LPs in the torque bounds).
- :mod:`~isodesign.sizing.nlp`: the nonlinear method (motors and gears under IPOPT).
- :mod:`~isodesign.sizing.catalogue`: the catalogue method (exact selection of drives).
- :mod:`~isodesign.sizing.outcome`: one solve's solution, the re-verified result, its tables
  and text.

Names are imported lazily, so validating a study's ``sizing:`` block
(:mod:`isodesign.sizing.sizing_block`) does not pay for importing cvxpy and CasADi.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "ConvexSizing": "convex.per_joint",
    "ConvexSolution": "outcome.solution",
    "SizingSolution": "outcome.solution",
    "METHODS": "objectives",
    "OBJECTIVES": "objectives",
    "RequirementCoefficients": "coefficients",
    "RequirementLevels": "coefficients",
    "requirement_coefficients": "coefficients",
    "SizingProblem": "problem",
    "SizingResult": "outcome.result",
    "write_sizing_tables": "outcome.sizing_table",
    "size_design": "run",
    "SizingSpec": "sizing_block",
    "Verification": "outcome.verify",
    "verify_design": "outcome.verify",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
