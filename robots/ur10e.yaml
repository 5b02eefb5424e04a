# ur10e: Universal Robots UR10e, standard DH. Sources: Universal Robots, "DH parameters for
# calculations of kinematics and dynamics" (UR support article, e-Series table: d1, a2, a3, d4,
# d5, d6), and the UR10e technical specifications / user manual (e-Series, "Technical
# specifications": working range and maximum speed per joint; reach 1300 mm).
# Limits: every joint +-360 deg (the data sheet's working range); max speeds from the data
# sheet (deg/s). Accelerations and jerks are not published: pickplace's rule for the built-in
# library (docs/robot-file.md), max_acceleration = 4/s x max_velocity, max_jerk = 10/s x
# max_acceleration.
# The UR geometry (axes 2, 3, 4 parallel, no spherical wrist): the UR-class closed form, eight
# solutions (docs/inverse-kinematics.md).
name: ur10e
description: Universal Robots UR10e (DH from UR's published table)
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: shoulder_pan,  d: 0.1807, a: 0, alpha:  90, min: -360, max: 360, max_velocity: 120, max_acceleration: 480, max_jerk: 4800}
  - {name: shoulder_lift, d: 0, a: -0.6127, alpha:   0, min: -360, max: 360, max_velocity: 120, max_acceleration: 480, max_jerk: 4800}
  - {name: elbow,         d: 0, a: -0.57155, alpha:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_1,       d: 0.17415, a: 0, alpha:  90, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_2,       d: 0.11985, a: 0, alpha: -90, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_3,       d: 0.11655, a: 0, alpha:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
poses:
  home: [0, -90, 0, -90, 0, 0]
# Controller conventions (docs/export.md): as for ur5. UR publish these DH parameters in the
# controller's own joint angles: q here is the angle the teach pendant shows (same zero: the arm
# stretched out along the base's -x axis; same directions). DH frame 0 is the controller's Base
# (ROS "base"), the last DH frame the tool flange with an all-zero TCP (ROS "tool0").
controllers:
  urscript:
    joint_zero: [0, 0, 0, 0, 0, 0]
    joint_sign: [1, 1, 1, 1, 1, 1]
    source: UR's published DH parameters are in the controller's joint angles, base and flange
  jointtrajectory:
    joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
    source: the joint names and angles of the ur_robot_driver (ROS), the controller's own
