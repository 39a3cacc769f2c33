# Convex sizing (cvxpy + Clarabel) over 20,000 random PUMA 560 configurations within the joint
# limits, operational point 0.1524 m out from the wrist: the cheapest torque bounds giving
# a_iso >= 2 m/s^2 and b_iso >= 5 rad/s^2 together with e_max >= 0.5 everywhere. Near-singular
# configurations (kappa(J) above 20) are left out of the sizing: isotropy there asks for
# torque growing like kappa(J). The sized design is analysed as variant `sized` beside the base.
name: puma560_random_sizing
description: Cheapest PUMA 560 torque bounds meeting a = 2, b = 5, e = 0.5 at 20,000 random configurations.
robot: puma560
tool: [0, 0, 0.1524]
configurations:
  kind: random
  count: 20000
  seed: 7
analyses: [isotropy]
sizing:
  method: convex
  objective: min_cost
  requirements: {a_iso: 2.0, b_iso: 5.0, e_max: 0.5}
  exclude: {kappa_J_above: 20}
