# seed6r in the standard (classic) DH convention: the same arm as robots/seed6r.yaml, derived
# in docs/kinematics.md ("The same arm in standard DH"). Row i is
# RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i), theta_i = q_i + offset; joint i turns
# about z_{i-1}. theta and d stay in their rows; a and alpha move up one row (standard a_i,
# alpha_i = modified a_i, alpha_i, i.e. the modified table's next row); a_6 = alpha_6 = 0 keep
# frame 6 on the flange, so the flange pose is identical for every q.
# tests/unit/dh_equivalence_test.cpp checks that over 1000 seeded random configurations.
name: seed6r-standard
description: seed6r, standard DH (same flange pose as the modified-DH robots/seed6r.yaml)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: j1, d:  60, a:   0, alpha: -90, offset:   0, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j2, d:   0, a: 150, alpha:   0, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j3, d:   0, a:  70, alpha: -90, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j4, d: 130, a:   0, alpha:  90, offset:   0, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j5, d:   0, a:   0, alpha: -90, offset:  90, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j6, d:  90, a:   0, alpha:   0, offset:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
poses:
  home: [0, 0, 0, 0, 0, 0]
