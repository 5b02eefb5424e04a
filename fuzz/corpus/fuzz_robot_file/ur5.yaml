# ur5: Universal Robots UR5, standard DH. No spherical wrist: the analytic solver does not
# apply, so IK uses the numeric solver. Limits: +-360 deg, 180 deg/s (the manufacturer's
# joint speed); accelerations and jerks are pickplace defaults.
name: ur5
description: Universal Robots UR5 (no spherical wrist)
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
