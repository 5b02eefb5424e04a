# ur5: Universal Robots UR5 (CB3), standard DH. No spherical wrist, but the UR geometry (axes 2,
# 3, 4 parallel): the UR-class closed form, eight solutions (docs/inverse-kinematics.md).
# Limits: +-360 deg, 180 deg/s (the manufacturer's joint speed); accelerations and jerks are
# pickplace defaults (the library's rule, docs/robot-file.md).
name: ur5
description: Universal Robots UR5 (CB3; no spherical wrist, the UR closed form)
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: shoulder_pan,  d: 0.089159, a: 0,        alpha:  90, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: shoulder_lift, d: 0,        a: -0.425,   alpha:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: elbow,         d: 0,        a: -0.39225, alpha:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_1,       d: 0.10915,  a: 0,        alpha:  90, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_2,       d: 0.09465,  a: 0,        alpha: -90, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: wrist_3,       d: 0.0823,   a: 0,        alpha:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
poses:
  home: [0, -90, 0, -90, 0, 0]
# Controller conventions (docs/export.md). Universal Robots publish these DH parameters in the
# controller's own joint angles: q here is the angle the teach pendant shows, same zero (all
# zeros: the arm stretched out along the base's -x axis, TCP at about (-817, -191, -5) mm), same
# directions. The DH base frame is the controller's Base (ROS "base"; ROS "base_link" is turned
# 180 deg about z from it) and the last DH frame is the tool flange with an all-zero TCP (ROS
# "tool0"). The ROS driver (ur_robot_driver) uses the same angles with its joint names.
controllers:
  urscript:
    joint_zero: [0, 0, 0, 0, 0, 0]
    joint_sign: [1, 1, 1, 1, 1, 1]
    source: UR's published DH parameters are in the controller's joint angles, base and flange
  jointtrajectory:
    joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
    source: the joint names and angles of the ur_robot_driver (ROS), the controller's own
