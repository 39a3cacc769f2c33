# Catalogue selection: the lightest strain-wave actuators from real datasheets
# (configs/catalogues/strain_wave_actuators.csv: ZeroErr eRob, HEBI H25, MyActuator RH) that give a
# UR5 a_iso >= 2 m/s^2 and b_iso >= 8 rad/s^2 together with operational speeds up to e = 0.5,
# at every configuration of a grid over its workspace. The choice is exact (tip-to-base branch
# and bound over every combination of parts); each joint's speed limit must cover the joint
# speeds that e = 0.5 needs. The URDF's link masses include UR's own drives, so the selected
# drives' masses are not added again (motors_in_links: true). The selected drives are re-analysed
# as variant `selected`; bom.csv lists them with their datasheet sources. Variant `base` is the
# robot file as given: the URDF's effort limits and no rotor inertia.
name: ur5_catalogue_drives
description: Lightest catalogue strain-wave actuators meeting a = 2 m/s^2, b = 8 rad/s^2, e = 0.5 together over a UR5 grid.
robot: robots/ur5.yaml
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -105, stop: -45, num: 5}
    q3: {start: 90, stop: 135, num: 4}
    q4: {start: -90, stop: 0, num: 2}
    q5: {start: 75, stop: 120, num: 4}
    q6: 0
analyses: [isotropy]
requirements:
  a_iso: {min: 2.0}
  b_iso: {min: 8.0}
  variants: [selected]
sizing:
  method: catalogue
  catalogue: strain_wave_actuators   # shipped: configs/catalogues/strain_wave_actuators.csv
  objective: min_mass
  requirements: {a_iso: 2.0, b_iso: 8.0, e_max: 0.5}
  motors_in_links: true
output:
  map_axes: [q2, q3]
