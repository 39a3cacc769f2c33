# Small end-to-end study run by .ci/run after the tests (well under 30 s).
# A 6 x 6 grid of PUMA 560 shoulder/elbow angles at a bent wrist, away from singularities,
# with a requirements gate that the design meets.
name: ci_smoke
description: CI smoke test, a small PUMA 560 grid away from singular configurations.
robot: puma560
tool: [0, 0, 0.1524]
variants:
  base: [1, 1, 1, 1, 1, 1]
  plus15: [1, 1.15, 1.15, 1, 1, 1]
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -60, stop: 0, num: 6}
    q3: {start: 120, stop: 180, num: 6}
    q4: 0
    q5: 45
    q6: 0
analyses: [isotropy, ab_curve]
requirements:
  a_iso: {min: 2.0}
  e_max: {min: 0.4}
output:
  chunk_size: 12
