# Franka Emika Panda (7 joints), to the flange, with the inertial parameters identified by Gaz et al.
#
# Sources:
#   [FCI-DH]  Franka Control Interface documentation, "Robot and interface specifications",
#             Denavit-Hartenberg parameters of the Panda (modified DH, Craig's convention), and
#             the flange at d = 0.107 m along z of frame 7
#             (https://frankaemika.github.io/docs/control_parameters.html).
#   [FCI-LIM] The same page, "Limits for Panda": joint ranges q_min/q_max [rad], joint speed
#             limits dq_max [rad/s] and joint torque limits tau_j_max [N*m].
#   [GAZ19]   C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic
#             Identification of the Franka Emika Panda Robot With Retrieval of Feasible Parameters
#             Using Penalty-Based Optimization", IEEE Robotics and Automation Letters 4(4), 2019,
#             Supplementary Material, tables VIII and IX: link masses [kg], centres of mass [m] in
#             the link (DH) frame, and inertia tensors about the centre of mass, axes of the link
#             frame [kg*m^2]; as published with the paper in the authors' repository
#             github.com/marcocognetti/FrankaEmikaPandaDynModel (matlab/ConvertDynPars2VREP).
#
# Left out, because no published source gives them: gear ratios and rotor inertias. The drives
# are stated joint side (gear_ratio 1, so motor and joint speed are the same number) and the
# rotor inertia is 0: the identified link inertias of [GAZ19] are the whole model. Friction,
# which [GAZ19] also identifies, is not part of this model.
#
# Units: SI and radians. Inertias are 3x3 tensors about the centre of mass (products are the
# tensor entries, as in [GAZ19]).
name: Franka Emika Panda (Gaz et al. 2019)
dh: modified
gravity: [0.0, 0.0, -9.81]
tool: [0.0, 0.0, 0.107]       # the flange: d = 0.107 m along z of frame 7 [FCI-DH]
joints:
  - name: panda_joint1
    a: 0.0                    # a_0, alpha_0, d_1 [FCI-DH]
    alpha: 0.0
    d: 0.333
    limits: [-2.8973, 2.8973]            # [FCI-LIM]
    mass: 4.970684                       # [GAZ19]
    com: [3.875e-03, 2.081e-03, 0.0]     # [GAZ19]
    inertia:                             # [GAZ19]
      - [7.0337e-01, -1.3900e-04, 6.7720e-03]
      - [-1.3900e-04, 7.0661e-01, 1.9169e-02]
      - [6.7720e-03, 1.9169e-02, 9.1170e-03]
    joint_torque_bound: 87.0             # [FCI-LIM]
    motor_speed_max: 2.1750              # dq_max [FCI-LIM] (gear ratio 1)
  - name: panda_joint2
    a: 0.0
    alpha: -pi/2
    d: 0.0
    limits: [-1.7628, 1.7628]
    mass: 0.646926
    com: [-3.141e-03, -2.872e-02, 3.495e-03]
    inertia:
      - [7.9620e-03, -3.9250e-03, 1.0254e-02]
      - [-3.9250e-03, 2.8110e-02, 7.0400e-04]
      - [1.0254e-02, 7.0400e-04, 2.5995e-02]
    joint_torque_bound: 87.0
    motor_speed_max: 2.1750
  - name: panda_joint3
    a: 0.0
    alpha: pi/2
    d: 0.316
    limits: [-2.8973, 2.8973]
    mass: 3.228604
    com: [2.7518e-02, 3.9252e-02, -6.6502e-02]
    inertia:
      - [3.7242e-02, -4.7610e-03, -1.1396e-02]
      - [-4.7610e-03, 3.6155e-02, -1.2805e-02]
      - [-1.1396e-02, -1.2805e-02, 1.0830e-02]
    joint_torque_bound: 87.0
    motor_speed_max: 2.1750
  - name: panda_joint4
    a: 0.0825
    alpha: pi/2
    d: 0.0
    limits: [-3.0718, -0.0698]
    mass: 3.587895
    com: [-5.317e-02, 1.04419e-01, 2.7454e-02]
    inertia:
      - [2.5853e-02, 7.7960e-03, -1.3320e-03]
      - [7.7960e-03, 1.9552e-02, 8.6410e-03]
      - [-1.3320e-03, 8.6410e-03, 2.8323e-02]
    joint_torque_bound: 87.0
    motor_speed_max: 2.1750
  - name: panda_joint5
    a: -0.0825
    alpha: -pi/2
    d: 0.384
    limits: [-2.8973, 2.8973]
    mass: 1.225946
    com: [-1.1953e-02, 4.1065e-02, -3.8437e-02]
    inertia:
      - [3.5549e-02, -2.1170e-03, -4.0370e-03]
      - [-2.1170e-03, 2.9474e-02, 2.2900e-04]
      - [-4.0370e-03, 2.2900e-04, 8.6270e-03]
    joint_torque_bound: 12.0
    motor_speed_max: 2.6100
  - name: panda_joint6
    a: 0.0
    alpha: pi/2
    d: 0.0
    limits: [-0.0175, 3.7525]
    mass: 1.666555
    com: [6.0149e-02, -1.4117e-02, -1.0517e-02]
    inertia:
      - [1.9640e-03, 1.0900e-04, -1.1580e-03]
      - [1.0900e-04, 4.3540e-03, 3.4100e-04]
      - [-1.1580e-03, 3.4100e-04, 5.4330e-03]
    joint_torque_bound: 12.0
    motor_speed_max: 2.6100
  - name: panda_joint7
    a: 0.088
    alpha: pi/2
    d: 0.0
    limits: [-2.8973, 2.8973]
    mass: 0.735522
    com: [1.0517e-02, -4.252e-03, 6.1597e-02]
    inertia:
      - [1.2516e-02, -4.2800e-04, -1.1960e-03]
      - [-4.2800e-04, 1.0027e-02, -7.4100e-04]
      - [-1.1960e-03, -7.4100e-04, 4.8150e-03]
    joint_torque_bound: 12.0
    motor_speed_max: 2.6100
