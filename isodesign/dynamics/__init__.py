"""dynamics layer: CasADi symbolic model, compiled batched evaluation, operational terms.

The one call most users need is :func:`evaluate_operational`.
"""

from isodesign.dynamics.compiled import (
    CompiledModel,
    compiled_model,
    eigenvalue_range,
    evaluate_operational,
)
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.symbolic import SymbolicModel, build_symbolic_model
from isodesign.dynamics.terms import JointSpaceTerms, OperationalTerms

__all__ = [
    "CompiledModel",
    "DesignParameters",
    "JointSpaceTerms",
    "OperationalTerms",
    "SymbolicModel",
    "build_symbolic_model",
    "compiled_model",
    "eigenvalue_range",
    "evaluate_operational",
    "nominal_parameters",
    "operational_terms",
]
