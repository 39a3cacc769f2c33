# The UR5 from its URDF (kinematics, link masses and inertias) driven by ZeroErr eRob integrated
# strain-wave actuators: eRob110H-100 at the shoulder pan, shoulder lift and elbow, eRob70H-100
# at the three wrist joints. The URDF's link masses (which include UR's own drives) are kept.
#
# Every drive figure is from ZeroErr's eRob Rotary Actuator User Manual V3.36, Table 2-1
# (sec. 2.2), without-brake units, as recorded in the notes of the actuator data set that
# configs/catalogues/strain_wave_actuators.csv comes from (see configs/catalogues/README.md):
#   eRob110H-100: peak start/stop torque 204 N*m, permissible maximum of the average load
#                 140 N*m, rated torque 87 N*m, maximum output speed 30 rpm, strain-wave input
#                 side inertia 277434 g*mm^2 (momentary maximum 369 N*m, not used here).
#   eRob70H-100:  peak start/stop torque 36 N*m, average load 14 N*m, rated torque 10 N*m,
#                 maximum output speed 30 rpm, input side inertia 47767 g*mm^2 (momentary 70).
# The torque bound the analysis uses is the repeated (start/stop) peak torque; 30 rpm is
# 30 * pi/30 = pi rad/s at the output.
name: UR5 with eRob drives (ur_description URDF)
urdf: ur5.urdf
tip: tool0
joints:
  - &erob110h_100
    gear_ratio: 100
    rotor_inertia: 277434e-9             # kg*m^2 (277434 g*mm^2)
    joint_torque_bound: 204              # start/stop
    repeated_peak_torque: 204
    rated_torque: 87
    average_torque_limit: 140
    max_speed: pi                        # 30 rpm
  - *erob110h_100
  - *erob110h_100
  - &erob70h_100
    gear_ratio: 100
    rotor_inertia: 47767e-9              # kg*m^2 (47767 g*mm^2)
    joint_torque_bound: 36               # start/stop
    repeated_peak_torque: 36
    rated_torque: 10
    average_torque_limit: 14
    max_speed: pi                        # 30 rpm
  - *erob70h_100
  - *erob70h_100
