# The paper's "+15 %" question over a workspace sweep: the same added joint-side
# torque as +15 % on joints 2 and 3 (40.54 N*m), spent optimally over all six joints so that the
# worst configuration of the grid gains the most. The grid avoids singular configurations
# (q5 >= 30 deg; sizing for isotropy at a singular configuration is infeasible, and says so).
# Requirements set the direction in (a, b, e^2): the base design's worst-case a_iso, b_iso and
# e_max over this grid; the optimiser maximises the uniform scale t met together everywhere.
# sizing_comparison.csv: worst-case a, b, e_max of the base design, the paper's choice, the optimum.
name: puma560_plus15_workspace
description: >
  PUMA 560 (AKB 1986), tool 0.1524 m out from the wrist, 945 configurations: the paper's +15 %
  on joints 2 and 3 against the same added torque spent optimally over the workspace.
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
    q2: {start: -90, stop: 30, num: 7}
    q3: {start: 120, stop: 200, num: 9}
    q4: {start: -90, stop: 90, num: 5}
    q5: {start: 30, stop: 90, num: 3}
    q6: 0
analyses: [isotropy]
sizing:
  method: convex
  objective: max_scale
  requirements: {a_iso: 1.455, b_iso: 9.548, e_max: 0.1635}
  budget: {kind: torque, match_scale: [1, 1.15, 1.15, 1, 1, 1]}
  compare_with_scale: [1, 1.15, 1.15, 1, 1, 1]
output:
  map_axes: [q2, q3]
