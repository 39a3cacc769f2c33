name: panda
description: >
  The Franka Emika Panda (7 joints, Gaz et al. 2019 identified inertia, Franka's torque limits)
  at its flange, over the shoulder-elbow plane (q2, q4) with the other joints at the ready pose
  (q1 = q3 = q5 = 0, q6 = 90 deg, q7 = 45 deg). Two tasks compared: the full 6-D twist and
  position only (vx, vy, vz, the redundancy left free). Which joints limit, and where, is in
  the limit_joint columns and the maps.
robot: panda
variants:
  full: {scale: [1, 1, 1, 1, 1, 1, 1]}
  position: {scale: [1, 1, 1, 1, 1, 1, 1], task: [vx, vy, vz]}
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -90, stop: 90, num: 13}
    q3: 0
    q4: {start: -170, stop: -10, num: 9}
    q5: 0
    q6: 90
    q7: 45
analyses: [isotropy, ab_curve]
output:
  map_axes: [q2, q4]
