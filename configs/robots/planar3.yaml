# A small 3-joint planar arm for tests and examples (not a real robot).
#
# Standard DH, all joint axes along base z, links of 0.5 / 0.4 / 0.2 m in the base x-y plane,
# gravity along -y so that it acts in the plane of motion. Each link is a uniform slender rod
# (mass m, length l): centre of mass at -l/2 on the DH x axis of its frame (standard DH puts
# frame i at the far end of link i), Iyy = Izz = m l^2 / 12 about the centre of mass.
# Drives: a nominal 100:1 gear, a 1e-5 kg*m^2 rotor and round motor-side torque bounds.
name: planar 3R
dh: standard
gravity: [0.0, -9.81, 0.0]
tool: [0.0, 0.0, 0.0]       # the end of link 3
task: [vx, vy, wz]          # planar: motion in the base x-y plane, turning about z
joints:
  - name: joint1
    a: 0.5
    alpha: 0.0
    d: 0.0
    limits: [-pi, pi]
    mass: 2.0
    com: [-0.25, 0.0, 0.0]
    inertia: [0.0, 2.0 * 0.5**2 / 12, 2.0 * 0.5**2 / 12, 0.0, 0.0, 0.0]
    gear_ratio: 100.0
    rotor_inertia: 1.0e-5
    motor_torque_bound: 0.5
  - name: joint2
    a: 0.4
    alpha: 0.0
    d: 0.0
    limits: [-150*deg, 150*deg]
    mass: 1.5
    com: [-0.2, 0.0, 0.0]
    inertia: [0.0, 1.5 * 0.4**2 / 12, 1.5 * 0.4**2 / 12, 0.0, 0.0, 0.0]
    gear_ratio: 100.0
    rotor_inertia: 1.0e-5
    motor_torque_bound: 0.3
  - name: joint3
    a: 0.2
    alpha: 0.0
    d: 0.0
    limits: [-150*deg, 150*deg]
    mass: 0.5
    com: [-0.1, 0.0, 0.0]
    inertia: [0.0, 0.5 * 0.2**2 / 12, 0.5 * 0.2**2 / 12, 0.0, 0.0, 0.0]
    gear_ratio: 50.0
    rotor_inertia: 1.0e-6
    motor_torque_bound: [-0.1, 0.1]
