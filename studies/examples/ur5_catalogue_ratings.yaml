# Catalogue selection against every rating: a UR5 carrying 3 kg, drives from the shipped
# strain-wave catalogue (every rating from ZeroErr's manual), meeting a_iso >= 5 m/s^2,
# b_iso >= 10 rad/s^2 at operational speeds up to e = 0.75 with the repeated (start/stop) peak
# torque, holding the 3 kg at every configuration of the grid within the rated torque, and
# carrying a pick-and-place cycle (rest to rest, time-optimal and jerk-limited moves, the 3 kg
# picked and placed) within every rating: its peak torque within the repeated peak, its RMS
# torque within the rated torque, its speeds within the speed limit, its cubic-mean torque
# within the gear's average-torque limit. Chosen by the momentary torque alone (the figure the
# catalogue used to give as its one torque), joint 2's drive could not hold the payload at
# reach: bom.csv lists each check, its margin and which one binds.
name: ur5_catalogue_ratings
description: Lightest catalogue drives for a UR5 carrying 3 kg, meeting the accelerations, holding and a pick-and-place cycle within every rating.
robot: robots/ur5.yaml
payload: {mass: 3.0}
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
duty_cycles:
  pick_place:
    units: deg
    waypoints:
      - {q: [0, -60, 90, 0, 60, 0]}
      - {q: [40, -45, 70, 0, 70, 0], dwell: 0.3, payload: 3.0}   # the payload picked here
      - {q: [0, -60, 90, 0, 60, 0], dwell: 0.3, payload: 0.0}    # and placed here
    limits:
      velocity: [90, 90, 90, 120, 120, 120]            # deg/s
      acceleration: [180, 180, 180, 360, 360, 360]     # deg/s^2
      jerk: [1800, 1800, 1800, 3600, 3600, 3600]       # deg/s^3
analyses: [isotropy]
sizing:
  method: catalogue
  catalogue: strain_wave_actuators
  objective: min_mass
  requirements: {a_iso: 5.0, b_iso: 10.0, e_max: 0.75, duty_cycles: [pick_place], holding: true}
  motors_in_links: true
output:
  map_axes: [q2, q3]
