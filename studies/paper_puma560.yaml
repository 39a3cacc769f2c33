# Bowling & Khatib (IROS 1995), figures 10-13, on the built-in PUMA 560 (AKB 1986 data).
#
# The paper does not state its configurations. These two were found by searching the AKB model
# (a 235k-point grid over q2, q3, q5, then refined) for the paper's reported condition numbers and
# limiting-actuator story; q1 and q6 change nothing (gravity is along joint 1, the tool lies on
# joint 6's axis). docs/paper-reproduction.md compares every reported number with isodesign's.
#   config_id 0, well conditioned:   q = [0, 33, -24, 0, 87, 0] deg   (figures 10, 11, 13)
#   config_id 1, poorly conditioned: q = [0, 33, 90, 0, 5.43, 0] deg  (figure 12, near the wrist
#                                    singularity q5 = 0)
# Variants:
#   wrist        Fig. 10: the wrist point (origin of frames 4-6), the paper's torque bounds
#   tool         Fig. 11 / 12: the point 0.1524 m (6 in) out along the last axis
#   tool_plus15  Fig. 13: as Fig. 11 with the torques of joints 2 and 3 raised 15 %
name: paper_puma560
description: >
  Bowling & Khatib 1995, figures 10-13: the PUMA 560 (AKB 1986 data, the paper's motor-side
  torque bounds {1.45, 1.70, 1.62, 0.30, 0.27, 0.26} N*m, W = I) at a well- and a
  poorly-conditioned configuration, at the wrist point and 0.1524 m out along the last axis,
  and with the torques of joints 2 and 3 raised 15 %.
robot: puma560
variants:
  wrist: {scale: [1, 1, 1, 1, 1, 1], tool: [0, 0, 0]}
  tool: {scale: [1, 1, 1, 1, 1, 1], tool: [0, 0, 0.1524]}
  tool_plus15: {scale: [1, 1.15, 1.15, 1, 1, 1], tool: [0, 0, 0.1524]}
configurations:
  kind: list
  units: deg
  values:
    - [0, 33, -24, 0, 87, 0]
    - [0, 33, 90, 0, 5.43, 0]
analyses: [isotropy, ab_curve]
