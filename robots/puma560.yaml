# puma560: the classic model as in Peter Corke's Robotics Toolbox (mdl_puma560), standard DH.
# Row i is RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i), theta_i = q_i + offset.
# Speed, acceleration and jerk limits are pickplace defaults (the toolbox model has none).
name: puma560
description: Unimation PUMA 560 (Robotics Toolbox kinematics)
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: waist,    d: 0.67183, a: 0,      alpha:  90, offset: 0, min: -160, max: 160, max_velocity: 150, max_acceleration: 600, max_jerk: 6000}
  - {name: shoulder, d: 0,       a: 0.4318, alpha:   0, offset: 0, min: -110, max: 110, max_velocity: 150, max_acceleration: 600, max_jerk: 6000}
  - {name: elbow,    d: 0.15005, a: 0.0203, alpha: -90, offset: 0, min: -135, max: 135, max_velocity: 150, max_acceleration: 600, max_jerk: 6000}
  - {name: wrist1,   d: 0.4318,  a: 0,      alpha:  90, offset: 0, min: -266, max: 266, max_velocity: 300, max_acceleration: 1200, max_jerk: 12000}
  - {name: wrist2,   d: 0,       a: 0,      alpha: -90, offset: 0, min: -100, max: 100, max_velocity: 300, max_acceleration: 1200, max_jerk: 12000}
  - {name: wrist3,   d: 0,       a: 0,      alpha:   0, offset: 0, min: -266, max: 266, max_velocity: 300, max_acceleration: 1200, max_jerk: 12000}
poses:
  home: [0, 0, 0, 0, 0, 0]
  ready: [0, 90, -90, 0, 0, 0]
# Controller conventions (docs/export.md): none recorded. The PUMA's own controller (VAL) runs
# none of URScript, RAPID or KRL, and how VAL's joint zeros relate to the toolbox model's is not
# recorded here: exported programs use the model's joint angles and say so in their header.
