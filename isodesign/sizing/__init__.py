"""Actuator sizing: convex (cvxpy + Clarabel) and nonlinear (CasADi + IPOPT) optimisation of
torque bounds, motors and gear ratios against isotropic-acceleration requirements."""

from isodesign.sizing.convex import ConvexSizing, ConvexSolution
from isodesign.sizing.requirements import (
    RequirementCoefficients,
    RequirementLevels,
    requirement_coefficients,
)
from isodesign.sizing.result import SizingResult, write_sizing_table, write_sizing_tables
from isodesign.sizing.run import size_design
from isodesign.sizing.spec import SizingSpec
from isodesign.sizing.verify import Verification, verify_design

__all__ = [
    "ConvexSizing",
    "ConvexSolution",
    "RequirementCoefficients",
    "RequirementLevels",
    "SizingResult",
    "SizingSpec",
    "Verification",
    "requirement_coefficients",
    "size_design",
    "verify_design",
    "write_sizing_table",
    "write_sizing_tables",
]
