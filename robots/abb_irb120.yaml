# abb_irb120: ABB IRB 120 (3 kg / 0.58 m), standard DH in ABB's own joint angles.
# Sources: ABB, "Product specification IRB 120" (3HAC035960-001; dimensions of the working range
# figure and "Robot motion": axis working range and maximum axis speed). Link dimensions: axis 2
# 290 mm above the foot, upper arm 270 mm, axis 4 70 mm above axis 3, axis 3 to the wrist centre
# 302 mm, wrist centre to the flange 72 mm (flange at (374, 0, 630) mm at the calibration
# position). Reach 580 mm (to the wrist centre). Accelerations and jerks are not published:
# pickplace's rule (docs/robot-file.md), 4/s x max_velocity and 10/s x max_acceleration.
# Model q = 0 is ABB's calibration position (upper arm upright, forearm and wrist pointing
# forward along x); joint directions are ABB's (axes 2, 3, 5 about +y, 4 and 6 about +x), as in
# ROS-Industrial's abb_irb120_support. The spherical wrist: the OPW closed form, 8 solutions.
name: abb_irb120
description: ABB IRB 120 (product specification dimensions and axis data)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: axis1, d: 290, a:   0, alpha: -90, offset:   0, min: -165, max: 165, max_velocity: 250, max_acceleration: 1000, max_jerk: 10000}
  - {name: axis2, d:   0, a: 270, alpha:   0, offset: -90, min: -110, max: 110, max_velocity: 250, max_acceleration: 1000, max_jerk: 10000}
  - {name: axis3, d:   0, a:  70, alpha: -90, offset:   0, min: -110, max:  70, max_velocity: 250, max_acceleration: 1000, max_jerk: 10000}
  - {name: axis4, d: 302, a:   0, alpha:  90, offset:   0, min: -160, max: 160, max_velocity: 320, max_acceleration: 1280, max_jerk: 12800}
  - {name: axis5, d:   0, a:   0, alpha: -90, offset:   0, min: -120, max: 120, max_velocity: 320, max_acceleration: 1280, max_jerk: 12800}
  - {name: axis6, d:  72, a:   0, alpha:   0, offset: 180, min: -400, max: 400, max_velocity: 420, max_acceleration: 1680, max_jerk: 16800}
poses:
  home: [0, 0, 0, 0, 0, 0]
  ready: [0, 0, 0, 0, 90, 0]
# Controller conventions (docs/export.md): the model's q is ABB's axis angle (same zero, same
# directions); DH frame 0 is ABB's base frame (at the foot, z up, x forward) and the last DH
# frame is tool0 (z out of the flange, x down at the calibration position).
controllers:
  rapid:
    joint_zero: [0, 0, 0, 0, 0, 0]
    joint_sign: [1, 1, 1, 1, 1, 1]
    source: ABB's calibration position and axis directions are the model's zero and directions; base frame and tool0 are the DH frames 0 and 6
  jointtrajectory:
    joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]
    source: the joint names of ROS-Industrial's abb_irb120_support, in ABB's angles
