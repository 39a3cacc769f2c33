"""Loads at the operational point: the wrench the tool can apply, the largest payload, and what
each joint's output bearing carries.

Package map:

- ``wrench``: force and moment capability f_iso, m_iso and the actuator that limits each.
- ``requirement_rows``: accelerations, wrenches and speed demanded together, as one row per
  actuator that stays linear in the torque bounds.
- ``trade_off``: the a-f and b-m trade-off curves, each piece labelled by its limiting actuator.
- ``payload``: the largest point mass (optionally with inertia) with which the requirements are
  still met.
- ``bearing_loads``: axial force, radial force and tilting moment at each joint's bearing.
"""
