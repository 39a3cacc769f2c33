# 2,000 random PUMA 560 configurations within the joint limits, carrying a 2 kg payload at a
# point 0.1524 m out from the wrist. The gate ignores exactly singular configurations but
# FAILS (exit 1) at a few near-singular poses (the elbow stretched, q3 close to 92.7 deg, or
# the wrist, q5 close to 0): run it to see what a violated requirement looks like in the
# terminal and in report.md.
name: puma560_random_payload
description: Random workspace sample with a 2 kg payload; a gate on a_iso.
robot: puma560
tool: [0, 0, 0.1524]
payload: {mass: 2.0, inertia: [0.002, 0.002, 0.001]}
variants:
  base: [1, 1, 1, 1, 1, 1]
  strong_shoulder: [1.3, 1.3, 1.15, 1, 1, 1]
configurations:
  kind: random
  count: 2000
  seed: 42
analyses: [isotropy, ab_curve]
requirements:
  a_iso: {min: 0.05}
  variants: [strong_shoulder]
  singular: ignore
output:
  chunk_size: 500
  ab_curve_limit: 200
  curve_plots_limit: 4
