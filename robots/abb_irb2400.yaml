# abb_irb2400: ABB IRB 2400/10 and /16 (1.55 m), standard DH in ABB's own joint angles.
# Sources: ABB, "Product specification IRB 2400" (3HAC042195-001; working range figure and
# "Robot motion": axis working range, maximum axis speed of the IRB 2400/10 and /16). Link
# dimensions: axis 2 100 mm forward of axis 1 and 615 mm above the foot, upper arm 705 mm,
# axis 4 135 mm above axis 3, axis 3 to the wrist centre 755 mm, wrist centre to the flange
# 85 mm (the same figures as the OPW parameters published for this arm). ABB states the reach
# as 1.55 m; the wrist centre's farthest distance from axis 1 in this model is 1.572 m (ABB's
# figure is measured at a reachable pose, not with the stretched arm horizontal: uncertain how).
# Axis 3 is driven through a parallel bar; ABB's axis 3 angle is still relative to the upper
# arm. Accelerations and jerks are not published: pickplace's rule (docs/robot-file.md), 4/s x
# max_velocity and 10/s x max_acceleration. Spherical wrist: the OPW closed form.
name: abb_irb2400
description: ABB IRB 2400/10, /16 (product specification dimensions and axis data)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: axis1, d: 615, a: 100, alpha: -90, offset:   0, min: -180, max: 180, max_velocity: 150, max_acceleration:  600, max_jerk:  6000}
  - {name: axis2, d:   0, a: 705, alpha:   0, offset: -90, min: -100, max: 110, max_velocity: 150, max_acceleration:  600, max_jerk:  6000}
  - {name: axis3, d:   0, a: 135, alpha: -90, offset:   0, min:  -60, max:  65, max_velocity: 150, max_acceleration:  600, max_jerk:  6000}
  - {name: axis4, d: 755, a:   0, alpha:  90, offset:   0, min: -200, max: 200, max_velocity: 360, max_acceleration: 1440, max_jerk: 14400}
  - {name: axis5, d:   0, a:   0, alpha: -90, offset:   0, min: -120, max: 120, max_velocity: 360, max_acceleration: 1440, max_jerk: 14400}
  - {name: axis6, d:  85, a:   0, alpha:   0, offset: 180, min: -400, max: 400, max_velocity: 450, max_acceleration: 1800, max_jerk: 18000}
poses:
  home: [0, 0, 0, 0, 0, 0]
  ready: [0, 0, 0, 0, 90, 0]
# Controller conventions (docs/export.md): the model's q is ABB's axis angle (same zero, same
# directions); DH frame 0 is ABB's base frame (at the foot), the last DH frame is tool0.
controllers:
  rapid:
    joint_zero: [0, 0, 0, 0, 0, 0]
    joint_sign: [1, 1, 1, 1, 1, 1]
    source: ABB's calibration position and axis directions are the model's zero and directions; base frame and tool0 are the DH frames 0 and 6
  jointtrajectory:
    joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]
    source: the joint names of ROS-Industrial's abb_irb2400_support, in ABB's angles
