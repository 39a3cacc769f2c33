# A few hand-picked PUMA 560 configurations (degrees) at the paper's two operational points:
# run this study twice, or copy it, to compare the wrist point (tool: [0, 0, 0]) with the point
# 6 in out (tool: [0, 0, 0.1524]); velocity weights favour linear speed (W = diag(1,1,1,0.1,0.1,0.1)).
name: puma560_paper_points
description: Hand-picked configurations, base bounds against the paper's +15 % on joints 2 and 3.
robot: puma560
tool: [0, 0, 0.1524]
velocity_weights: [1, 1, 1, 0.1, 0.1, 0.1]
variants:
  base: [1, 1, 1, 1, 1, 1]
  plus15: [1, 1.15, 1.15, 1, 1, 1]
configurations:
  kind: list
  units: deg
  values:
    - [0, -45, 150, 0, 45, 0]
    - [0, -30, 170, 0, 60, 0]
    - [20, -60, 120, 30, -45, 10]
    - [0, -60, 135, 0, 30, 0]
analyses: [isotropy, ab_curve]
