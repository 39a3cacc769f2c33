"""The dynamics layer: CasADi symbolic model, compiled batched evaluation, operational terms.

The one call most users need is :func:`evaluate_operational`. Names are re-exported lazily,
so that importing one module (the small-matrix kernels of :mod:`~isodesign.dynamics.spectra`,
say) does not import CasADi.

- :mod:`~isodesign.dynamics.spatial`: CasADi spatial-vector algebra, in the base frame.
- :mod:`~isodesign.dynamics.symbolic`: the CasADi graph of A, J, g, Gamma, H.
- :mod:`~isodesign.dynamics.layout`: the layout of the compiled output and its cache key.
- :mod:`~isodesign.dynamics.compiled`: that graph compiled to C, cached, evaluated in batches.
- :mod:`~isodesign.dynamics.spectra`: eigenvalue / singular-value extremes of small matrices.
- :mod:`~isodesign.dynamics.operational`: the NumPy operational terms (the no-compiler fallback
  of :func:`evaluate_operational`) and :func:`~isodesign.dynamics.operational.task_inverse`, the
  one NumPy inverse of the Jacobian (the C driver's Gauss-Jordan inverse is its compiled twin).
- :mod:`~isodesign.dynamics.parameters`, :mod:`~isodesign.dynamics.terms`: the design-parameter
  vector and the result arrays every layer reads.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "CompiledModel": "compiled",
    "compiled_model": "compiled",
    "evaluate_operational": "compiled",
    "operational_terms": "operational",
    "DesignParameters": "parameters",
    "nominal_parameters": "parameters",
    "eigenvalue_range": "spectra",
    "singular_value_range": "spectra",
    "SymbolicModel": "symbolic",
    "build_symbolic_model": "symbolic",
    "JointSpaceTerms": "terms",
    "OperationalTerms": "terms",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
