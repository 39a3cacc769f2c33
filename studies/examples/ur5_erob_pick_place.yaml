# A pick-and-place duty cycle on a UR5 driven by ZeroErr eRob actuators (robots/ur5_erob.yaml,
# every rating from ZeroErr's manual): the arm moves from a rest pose to a pick pose, picks up
# 3 kg, moves back and sets it down, and the cycle repeats. Each move is rest to rest,
# time-optimal and jerk-limited (Ruckig) within the stated per-joint limits. The gate asks
# every drive to carry the cycle within each rating it states (repeated peak torque, rated
# torque against the RMS torque, speed, the gear's average-torque limit) and to hold the 3 kg
# within its rated torque at every configuration of the grid. A second cycle, `wave`, is read
# from a CSV file in the logged-cycle format: a synthetic sweep (q1 = 0.4 sin(pi t),
# q5 = 60 deg + 0.3 sin(2 pi t) rad over 2 s at 100 Hz, the other joints at the rest pose),
# written by formula to show the format, with no velocity columns, so they are taken from
# a spline through the positions.
#
# Outputs besides isotropy.csv: duty_cycle.csv (one row per variant, cycle and joint),
# trajectories/pick_place.csv and trajectories/wave.csv (t, q, qd, qdd, tau per joint), the
# duty-cycle section of report.md and the duty-cycle figures under plots/.
name: ur5_erob_pick_place
description: A 3 kg pick-and-place cycle on a UR5 with eRob drives, checked against every rating.
robot: robots/ur5_erob.yaml
configurations:
  kind: grid
  units: deg
  joints:
    q1: 0
    q2: {start: -150, stop: -30, num: 5}
    q3: {start: 30, stop: 120, num: 4}
    q4: {start: -90, stop: 0, num: 2}
    q5: 60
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
  wave:
    file: ur5_erob_wave_cycle.csv
requirements:
  duty_cycles: [pick_place, wave]
  holding: true
output:
  map_axes: [q2, q3]
