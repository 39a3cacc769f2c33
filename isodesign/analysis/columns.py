"""Table columns of the analysis results: field names and their headers with SI units."""

from __future__ import annotations

from collections.abc import Sequence

ISOTROPY_COLUMNS = {
    "a_iso": "a_iso [m/s^2]",
    "a_limit_joint": "a_limit_joint",
    "b_iso": "b_iso [rad/s^2]",
    "b_limit_joint": "b_limit_joint",
    "e_max": "e_max [-]",
    "e_limit_joint": "e_limit_joint",
    "kappa_Ev": "kappa_Ev [-]",
    "kappa_Ew": "kappa_Ew [-]",
    "status": "status",
}
"""Isotropy field name -> table column header (ASCII), in table order."""

WRENCH_COLUMNS = {
    "f_iso": "f_iso [N]",
    "f_limit_joint": "f_limit_joint",
    "m_iso": "m_iso [N*m]",
    "m_limit_joint": "m_limit_joint",
}
"""Wrench capability field name -> table header, in table order (after ``status``)."""

PAYLOAD_COLUMNS = {"max_payload": "max_payload [kg]"}
"""Field name -> table header of the payload columns (last, when a study asks for them)."""

AB_CURVE_COLUMNS = ("variant", "config_id", "vertex", "b [rad/s^2]", "a [m/s^2]", "limit_joint")
"""Columns of ab_curve.csv (long form: one row per curve vertex, from b = 0 to a = 0)."""


def isotropy_columns(
    dof: int,
    prismatic: Sequence[bool] = (),
    extra: Sequence[str] = (),
    *,
    payload: bool = False,
) -> tuple[str, ...]:
    """Columns of isotropy.csv for an arm of ``dof`` joints (``prismatic[i]``: joint i+1 in m),
    ``extra`` per-configuration columns (a workspace's target) after the joint values, then the
    isotropy, the wrench capability and (``payload``) the largest payload."""
    sliding = list(prismatic) or [False] * dof
    return (
        "variant",
        "config_id",
        *(f"q{i + 1} [{'m' if sliding[i] else 'rad'}]" for i in range(dof)),
        *extra,
        *ISOTROPY_COLUMNS.values(),
        *WRENCH_COLUMNS.values(),
        *(PAYLOAD_COLUMNS.values() if payload else ()),
    )
