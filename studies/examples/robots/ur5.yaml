# The UR5 from its URDF (kinematics, link masses and inertias, effort limits). No joints:
# entries: UR publishes no rotor inertias or gear ratios, so none are stated here. The catalogue
# study replaces the drives (torque bounds, gear ratios, rotor inertias) and so prints no notice
# about them; the URDF's link masses already include UR's own drives, which the study states
# with motors_in_links: true.
name: UR5 (ur_description URDF)
urdf: ur5.urdf
tip: tool0
