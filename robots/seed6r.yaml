# seed6r: the 6-DOF anthropomorphic arm of the student report (shared/REFERENCE.md).
# Modified (Craig) DH: row i is RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i),
# theta_i = q_i + offset. Here alpha/a are alpha_{i-1}/a_{i-1}.
# Limits are pickplace's documented defaults for a small desktop arm (the report gives none):
# +-180 deg on joints 1-5, +-360 deg on joint 6; 120 deg/s on the arm joints, 180 deg/s on the
# wrist; accelerations and jerks in deg/s^2 and deg/s^3.
name: seed6r
description: Student-report 6R arm, 150 mm upper arm, 70 mm elbow offset, 130 mm forearm, 90 mm wrist-to-flange
units: {length: mm, angle: deg}
convention: modified
joints:
  - {name: j1, alpha:   0, a:   0, d:  60, offset:   0, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j2, alpha: -90, a:   0, d:   0, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j3, alpha:   0, a: 150, d:   0, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j4, alpha: -90, a:  70, d: 130, offset:   0, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j5, alpha:  90, a:   0, d:   0, offset:  90, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j6, alpha: -90, a:   0, d:  90, offset:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
poses:
  home: [0, 0, 0, 0, 0, 0]
# Controller conventions (docs/export.md): none. seed6r is the student report's arm and has no
# controller of its own: exported programs use the model's joint angles (its DH zeros and
# directions) and say so in their header.
