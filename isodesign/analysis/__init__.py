"""The ellipsoid-expansion analysis: the faces of the admissible set (``faces``, any arm and
task: the one place of the analysis formula), normalisation, isotropic accelerations, curves,
surface, checks; loads at the operational point (``wrench``, ``requirement_rows``, ``trade_off``,
``payload``, ``bearing_loads``); ``status`` (the one status type) and ``columns`` (the tables'
columns).

Names are re-exported lazily so that ``import isodesign.analysis.isotropy`` (what the study
workers need) does not pay for cvxpy and matplotlib. The functions ``isotropy``, ``ab_curve``
and ``normalise`` share their module's name, so import them from the module:
``from isodesign.analysis.isotropy import isotropy``.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "ABCurve": "ab_curve",
    "ABSegment": "ab_curve",
    "ABVertex": "ab_curve",
    "ab_curves": "ab_curve",
    "ConfigurationAnalysis": "configuration",
    "Faces": "faces",
    "evaluate_faces": "faces",
    "task_faces": "faces",
    "analyse_configuration": "configuration",
    "IsotropyBatch": "isotropy",
    "isotropy_from_normalised": "isotropy",
    "isotropy_of_variants": "isotropy",
    "ManipulabilityBatch": "manipulability",
    "dynamic_manipulability": "manipulability",
    "NormalisedTerms": "normalise",
    "PolytopeCheck": "polytope",
    "isotropic_acceleration_by_optimisation": "polytope",
    "polytope_check": "polytope",
    "IsotropicSurface": "surface",
    "SpeedCurve": "surface",
    "isotropic_surface": "surface",
    "BearingLimits": "bearing_loads",
    "BearingLoads": "bearing_loads",
    "bearing_loads": "bearing_loads",
    "PayloadLimit": "payload",
    "max_payload": "payload",
    "CapabilityRows": "requirement_rows",
    "Requirement": "requirement_rows",
    "capability_rows": "requirement_rows",
    "evaluate_capability_rows": "requirement_rows",
    "TradeOffCurve": "trade_off",
    "trade_off_curve": "trade_off",
    "wrench_curves": "trade_off",
    "WrenchCapability": "wrench",
    "WrenchMap": "wrench",
    "evaluate_wrench_map": "wrench",
    "wrench_capability": "wrench",
    "plot_ab_curves": "plots",
    "plot_isotropy_curves": "plots",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
