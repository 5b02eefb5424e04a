# kuka_kr6_r900: KUKA KR 6 R900 sixx (KR AGILUS, 901.5 mm), standard DH in KUKA's axis angles.
# Sources: KUKA, "KR AGILUS sixx Specification" (Spez KR AGILUS sixx, V-series; "Principal data"
# and "Axis data": range of motion and speed with rated payload per axis; the working envelope
# figure). Link dimensions: axis 2 25 mm forward of axis 1 and 400 mm above the foot, upper arm
# 455 mm, axis 4 35 mm above axis 3, axis 3 to the wrist centre 420 mm, wrist centre to the
# flange 80 mm; reach 901.5 mm (to the wrist centre).
# KUKA's zero: the arm stretched out horizontally forward (A2 = 0 upper arm horizontal, A3 = 0
# forearm in line with it); home is A2 = -90, A3 = +90 (upper arm upright). KUKA's axis
# directions: A1 and A4, A6 turn the other way from +z and +x (A1 positive is clockwise seen from
# above), A2, A3, A5 about +y; as in ROS-Industrial's kuka_kr6_support. DH frame 0 is turned
# 180 deg about x from the foot (z0 = axis 1 = -z): `base` puts it back.
# Accelerations and jerks are not published: pickplace's rule (docs/robot-file.md), 4/s x
# max_velocity and 10/s x max_acceleration. Spherical wrist: the OPW closed form.
name: kuka_kr6_r900
description: KUKA KR 6 R900 sixx (KR AGILUS; specification dimensions and axis data)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: A1, d: -400, a:  25, alpha:  90, offset:   0, min: -170, max: 170, max_velocity: 360, max_acceleration: 1440, max_jerk: 14400}
  - {name: A2, d:    0, a: 455, alpha:   0, offset:   0, min: -190, max:  45, max_velocity: 300, max_acceleration: 1200, max_jerk: 12000}
  - {name: A3, d:    0, a:  35, alpha:  90, offset: -90, min: -120, max: 156, max_velocity: 360, max_acceleration: 1440, max_jerk: 14400}
  - {name: A4, d: -420, a:   0, alpha: -90, offset:   0, min: -185, max: 185, max_velocity: 381, max_acceleration: 1524, max_jerk: 15240}
  - {name: A5, d:    0, a:   0, alpha:  90, offset:   0, min: -120, max: 120, max_velocity: 388, max_acceleration: 1552, max_jerk: 15520}
  - {name: A6, d:  -80, a:   0, alpha: 180, offset: 180, min: -350, max: 350, max_velocity: 615, max_acceleration: 2460, max_jerk: 24600}
base: {xyz: [0, 0, 0], rpy: [180, 0, 0]}
poses:
  home: [0, -90, 90, 0, 0, 0]
# Controller conventions (docs/export.md): the model's q is KUKA's axis angle (same zero, same
# directions). The controller's ROBROOT is the foot (z up, x forward): DH frame 0 turned back by
# 180 deg about x. KUKA's FLANGE frame has x out of the flange; at the zero pose we take it as
# parallel to ROBROOT (x forward, z up): the last DH frame (z out of the flange, x down) turned
# by -90 deg about y. That flange orientation is our reading of KUKA's convention, not checked
# on a controller: check a LIN pose on the pendant before running.
controllers:
  krl:
    joint_zero: [0, 0, 0, 0, 0, 0]
    joint_sign: [1, 1, 1, 1, 1, 1]
    base: {xyz: [0, 0, 0], rpy: [180, 0, 0]}
    flange: {xyz: [0, 0, 0], rpy: [0, -90, 0]}
    source: KUKA's axis angles and directions are the model's; ROBROOT at the foot; FLANGE x out of the flange (orientation not checked on a controller)
  jointtrajectory:
    joint_names: [joint_a1, joint_a2, joint_a3, joint_a4, joint_a5, joint_a6]
    source: the joint names of ROS-Industrial's kuka_kr6_support, in KUKA's angles
