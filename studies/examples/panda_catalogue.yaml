# Catalogue selection for a redundant arm: the lightest strain-wave actuators from the shipped
# catalogue (configs/catalogues/strain_wave_actuators.csv) that give the 7-joint Franka Panda
# a_iso >= 5 m/s^2 and b_iso >= 50 rad/s^2 together with operational speeds up to e = 0.2, at
# every configuration of a grid around its ready pose. The faces of the Panda's zonotope couple
# joints, so the choice is made by the exact branch and bound over boxes of drives (each complete
# combination checked face by face, pruning only by proven bounds), over a designer's shortlist
# of three parts per joint. The Panda's link masses include its own drives (motors_in_links:
# true). The selected drives are re-analysed as variant `selected`; bom.csv lists them.
name: panda_catalogue
description: Lightest catalogue strain-wave actuators meeting a = 5 m/s^2, b = 50 rad/s^2, e = 0.2 together over a Panda grid.
robot: panda
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -30, stop: 30, num: 3}
    q3: 0
    q4: {start: -150, stop: -90, num: 2}
    q5: 0
    q6: 110
    q7: 45
analyses: [isotropy]
requirements:
  a_iso: {min: 5.0}
  b_iso: {min: 50.0}
  variants: [selected]
sizing:
  method: catalogue
  catalogue: strain_wave_actuators
  objective: min_mass
  requirements: {a_iso: 5.0, b_iso: 50.0, e_max: 0.2}
  motors_in_links: true
  allowed:
    1: [eRob80H-100, eRob90H-100, eRob110H-100]
    2: [eRob80H-100, eRob90H-100, eRob110H-100]
    3: [eRob80H-100, eRob90H-100, eRob110H-100]
    4: [eRob80H-100, eRob90H-100, eRob110H-100]
    5: [eRob70F-50, eRob70H-50, eRob80H-50]
    6: [eRob70F-50, eRob70H-50, eRob80H-50]
    7: [eRob70F-50, eRob70H-50, eRob80H-50]
output:
  map_axes: [q2, q4]
