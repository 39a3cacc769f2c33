# Nonlinear actuator sizing (CasADi + IPOPT): the lightest motors and gear ratios that give
# a_iso >= 1 m/s^2, b_iso >= 6 rad/s^2 together with e_max >= 0.1 everywhere on a grid of the
# PUMA 560 workspace (tool 0.1524 m out). Rotor inertia and motor mass grow with the rated
# torque (Budinger et al. 2012 power laws; the mass coefficient is illustrative: set yours from
# a catalogue); gear ratios may move within 0.5x..2x of the PUMA's. Warm-started from the
# convex (cvxpy + Clarabel) solution; the sized design is re-analysed as variant `sized`.
name: puma560_nlp_sizing
description: Lightest motors and gears meeting a = 1 m/s^2, b = 6 rad/s^2, e = 0.1 together over a PUMA 560 grid.
robot: puma560
tool: [0, 0, 0.1524]
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -90, stop: 30, num: 7}
    q3: {start: 120, stop: 200, num: 5}
    q4: {start: -90, stop: 90, num: 3}
    q5: {start: 30, stop: 90, num: 3}
    q6: 0
analyses: [isotropy]
requirements:
  a_iso: {min: 1.0}
  b_iso: {min: 6.0}
  variants: [sized]
sizing:
  method: nlp
  objective: min_mass
  requirements: {a_iso: 1.0, b_iso: 6.0, e_max: 0.1}
  nlp:
    gear_ratio_range: [0.5, 2.0]
output:
  map_axes: [q2, q3]
