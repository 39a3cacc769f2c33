# A workspace sweep of the PUMA 560: shoulder (q2) x elbow (q3) over their joint limits, at
# six wrist bends q5 (q5 = 0, the wrist singularity, is left out). 49 x 55 x 6 = 16,170
# configurations per variant; the maps show, for each (q2, q3), the worst value over q5.
name: puma560_workspace
description: >
  PUMA 560 (AKB 1986 data) with the operational point 0.1524 m out from the wrist, as in the
  paper's Fig. 11. Base torque bounds against the paper's +15 % on joints 2 and 3.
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
    q2: {start: -225, stop: 15, num: 49}
    q3: {start: -45, stop: 225, num: 55}
    q4: 0
    q5: {start: -90, stop: 90, num: 6}
    q6: 0
analyses: [isotropy]
output:
  chunk_size: 5000
  map_axes: [q2, q3]
