"""The ellipsoid-expansion analysis: what an arm's drives allow it to do at a configuration.

Package map:

- ``faces``: the faces of the admissible set, every per-actuator (per-facet) coefficient, for
  any arm and task: the one place of the analysis formula.
- ``normalise``: the faces scaled by the torque bounds.
- ``isotropy``: isotropic accelerations a, b and the sustainable speed e_max, batched.
- ``ab_curve``, ``surface``, ``envelope``: the a-b curve, the a-b-e surface and its boundary
  curves, and the exact 2-D lower envelope they share.
- ``loads``: loads at the operational point: force and moment capability, accelerations and
  wrenches demanded together, the a-f and b-m curves, the largest payload, and what each
  joint's bearing carries.
- ``configuration``: everything said about one configuration (``isodesign analyse``).
- ``manipulability``: Yoshikawa's dynamic manipulability ellipsoid, for comparison.
- ``polytope``: an independent check of a by convex optimisation (cvxpy + Clarabel).
- ``status``: the one status type; ``columns``: the tables' columns with their units.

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
    "BearingLimits": "loads.bearing_loads",
    "BearingLoads": "loads.bearing_loads",
    "bearing_loads": "loads.bearing_loads",
    "PayloadLimit": "loads.payload",
    "max_payload": "loads.payload",
    "CapabilityRows": "loads.requirement_rows",
    "Requirement": "loads.requirement_rows",
    "capability_rows": "loads.requirement_rows",
    "evaluate_capability_rows": "loads.requirement_rows",
    "TradeOffCurve": "loads.trade_off",
    "trade_off_curve": "loads.trade_off",
    "wrench_curves": "loads.trade_off",
    "WrenchCapability": "loads.wrench",
    "WrenchMap": "loads.wrench",
    "evaluate_wrench_map": "loads.wrench",
    "wrench_capability": "loads.wrench",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
