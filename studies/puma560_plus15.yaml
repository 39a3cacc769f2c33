# The paper's "+15 %" question, answered optimally.
#
# Bowling & Khatib (1995, Fig. 13) raise the torque bounds of joints 2 and 3 by 15 %. That adds
# 0.15 * (183.26 + 87.0102) = 40.54 N*m of joint-side torque. This study spends the same added
# torque optimally over all six joints: it maximises the uniform requirement scale t, with
# (a, b, e^2) = t * (a*, b*, e*^2), where (a*, b*, e*) are the base design's own a_iso, b_iso and
# e_max at this configuration (so t is "how much of the base design's isotropy is met together").
# sizing_comparison.csv (and run.json "sizing.comparison") gives a, b, e_max, the condition
# numbers and the limiting joints of the base design, the paper's choice and the optimal one.
#
# Configuration: the well-conditioned configuration of studies/paper_puma560.yaml (figures 11
# and 13: kappa(E_v) = 2.85, kappa(E_w) = 2.09 at the tool, joint 2 limiting a, b and e_max);
# requirements are its base a_iso, b_iso and e_max (isodesign analyse puma560
# --q=0,33,-24,0,87,0 --deg --tool 0,0,0.1524 --json).
#
# Workspace version: studies/puma560_plus15_workspace.yaml, the same question over a grid that avoids singular configurations
# (sizing for isotropy at a singular configuration is infeasible and reported so), e.g.
#   configurations:
#     kind: grid
#     units: deg
#     joints: {q1: 0, q2: {start: -90, stop: 30, num: 7}, q3: {start: 120, stop: 200, num: 9},
#              q4: {start: -90, stop: 90, num: 5}, q5: {start: 30, stop: 90, num: 3}, q6: 0}
name: puma560_plus15
description: >
  PUMA 560 (AKB 1986), operational point 0.1524 m out from the wrist: the paper's +15 % on
  joints 2 and 3 against the same added torque spent optimally (cvxpy + Clarabel, max_scale).
robot: puma560
tool: [0, 0, 0.1524]
variants:
  base: [1, 1, 1, 1, 1, 1]
  plus15: [1, 1.15, 1.15, 1, 1, 1]
configurations:
  kind: list
  units: deg
  values:
    - [0, 33, -24, 0, 87, 0]
analyses: [isotropy, ab_curve]
sizing:
  method: convex
  objective: max_scale
  requirements: {a_iso: 9.1655, b_iso: 60.193, e_max: 1.7825}
  budget: {kind: torque, match_scale: [1, 1.15, 1.15, 1, 1, 1]}
  compare_with_scale: [1, 1.15, 1.15, 1, 1, 1]
