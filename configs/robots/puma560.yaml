# PUMA 560 with the Armstrong-Khatib-Burdick (1986) model, as used by Bowling & Khatib (1995).
#
# Sources:
#   [AKB]  B. Armstrong, O. Khatib, J. Burdick, "The Explicit Dynamic Model and Inertial Parameters
#          of the PUMA 560 Arm", ICRA 1986 - kinematics (modified DH), link masses, centres of mass,
#          inertias, gear ratios, "motor + drive inertia at the joint" (cross-read from P. Corke's
#          toolbox models/mdl_puma560akb.m and S. Menon's SCL specs/Puma/Puma-AKB86.xml; see
#          the repository's docs/method.md, "The PUMA 560 data").
#   [BK95] A. Bowling, O. Khatib, "Analysis of the Acceleration Characteristics of Non-Redundant
#          Manipulators", IROS 1995 - motor-side torque bounds (max minus breakaway, N*m).
#   [RTB]  P. Corke, Robotics Toolbox for MATLAB, models/mdl_puma560.m, qlim (degrees). Joints 2
#          and 3 turn the other way in the AKB convention (AKB ready pose q2 = -90 deg, q3 = +90 deg;
#          RTB's is q2 = +90, q3 = -90), so their RTB limits [-45, 225] and [-225, 45] are mirrored.
#
# Units: SI and radians. Numbers may be written as arithmetic with `pi` and `deg` (= pi/180).
# rotor_inertia is motor side: the AKB inertia at the joint divided by G^2 (the joint sees G^2 J_m).
# Inertias are [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] about the centre of mass in the link frame [AKB].
name: PUMA 560 (AKB 1986)
dh: modified
gravity: [0.0, 0.0, -9.81]
tool: [0.0, 0.0, 0.0]     # the wrist point: the common origin of frames 4-6 [AKB]
joints:
  - name: waist
    a: 0.0                # a_0 [AKB]
    alpha: 0.0            # alpha_0 [AKB]
    d: 0.0
    limits: [-160*deg, 160*deg]          # [RTB]
    # AKB did not measure link 1's mass. Its centre of mass lies on the joint-1 axis and link 1
    # only ever turns about that fixed axis, so any mass there (and Ixx, Iyy) leaves the dynamics
    # unchanged: mass 0 here. Only Izz = 0.35 [AKB] acts; Ixx = Iyy = Izz/2 (a flat disc, the
    # smallest values that satisfy the triangle inequality) are placeholders without effect.
    mass: 0.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.175, 0.175, 0.35, 0.0, 0.0, 0.0]
    gear_ratio: -62.61                   # [AKB]
    rotor_inertia: 1.14 / 62.61**2       # 1.14 kg*m^2 at the joint [AKB]
    motor_torque_bound: 1.45             # [BK95]
  - name: shoulder
    a: 0.0
    alpha: -pi/2
    d: 0.2435
    limits: [-225*deg, 45*deg]           # [RTB], mirrored
    mass: 17.40
    com: [0.068, 0.006, -0.016]
    inertia: [0.130, 0.524, 0.539, 0.0, 0.0, 0.0]
    gear_ratio: 107.8
    rotor_inertia: 4.71 / 107.8**2
    motor_torque_bound: 1.70
  - name: elbow
    a: 0.4318
    alpha: 0.0
    d: -0.0934
    limits: [-45*deg, 225*deg]           # [RTB], mirrored
    mass: 4.80
    com: [0.0, -0.070, 0.014]
    # As published [AKB]; violates the triangle inequality (0.066 + 0.0125 < 0.086), as identified
    # data often do: loads unchanged; `isodesign validate puma560` reports it, other commands
    # stay quiet about this known data.
    inertia: [0.066, 0.0125, 0.086, 0.0, 0.0, 0.0]
    gear_ratio: -53.71
    rotor_inertia: 0.83 / 53.71**2
    motor_torque_bound: 1.62
  - name: wrist_roll
    a: -0.0203
    alpha: pi/2
    d: 0.4331
    limits: [-110*deg, 170*deg]          # [RTB]
    mass: 0.82
    com: [0.0, 0.0, -0.019]
    inertia: [1.8e-3, 1.8e-3, 1.3e-3, 0.0, 0.0, 0.0]
    gear_ratio: 76.04
    rotor_inertia: 0.200 / 76.04**2
    motor_torque_bound: 0.30
  - name: wrist_pitch
    a: 0.0
    alpha: -pi/2
    d: 0.0
    limits: [-100*deg, 100*deg]          # [RTB]
    mass: 0.34
    com: [0.0, 0.0, 0.0]
    inertia: [0.3e-3, 0.3e-3, 0.4e-3, 0.0, 0.0, 0.0]
    gear_ratio: 71.92
    rotor_inertia: 0.179 / 71.92**2
    motor_torque_bound: 0.27
  - name: wrist_yaw
    a: 0.0
    alpha: pi/2
    d: 0.0
    limits: [-266*deg, 266*deg]          # [RTB]
    mass: 0.09
    com: [0.0, 0.0, 0.032]
    inertia: [0.15e-3, 0.15e-3, 0.04e-3, 0.0, 0.0, 0.0]
    gear_ratio: 76.69
    rotor_inertia: 0.193 / 76.69**2
    motor_torque_bound: 0.26
