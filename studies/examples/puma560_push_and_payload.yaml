# A push while moving, and the largest payload, on the built-in PUMA 560 (AKB 1986 data) with the
# operational point 0.1524 m out from the wrist, over a 13 x 15 grid of shoulder and elbow angles
# at a bent wrist. The gate asks for a 30 N push in any direction while accelerating at 1 m/s^2
# in any direction (both at once), and for 30 N held at rest. The wrench curves (a-f and b-m)
# show what else each configuration can trade; the maps show the largest payload with which the
# same push and acceleration still hold. The grid stops short of the elbow singularity (q3 near
# 92.7 deg) and of the poses where the wrist passes over the axis of joint 1: the combined
# requirement fails next to both.
name: puma560_push_and_payload
description: >
  PUMA 560, tool 0.1524 m out from the wrist: a 30 N push while accelerating at 1 m/s^2, the
  a-f and b-m wrench curves, and the largest payload that still allows both, over a
  shoulder-elbow grid.
robot: puma560
tool: [0, 0, 0.1524]
variants:
  base: [1, 1, 1, 1, 1, 1]
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -180, stop: -90, num: 13}
    q3: {start: -30, stop: 75, num: 15}
    q4: 0
    q5: 45
    q6: 0
analyses: [isotropy, wrench_curve, max_payload]
max_payload: {a_iso: 1.0, f_iso: 30}
requirements:
  f_iso: {min: 30}
  together: {a_iso: 1.0, f_iso: 30}
output:
  ab_curve_limit: 15
