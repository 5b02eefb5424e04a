# Acceleration and jerk limits of arm_fixed.urdf (docs/robot-file.md, "URDF"): deg/s^2 and
# deg/s^3; defaults for every joint not named, values per joint by the URDF joint's name.
units: {angle: deg}
defaults: {max_acceleration: 400, max_jerk: 4000}
joints:
  j6: {max_velocity: 300, max_acceleration: 900, max_jerk: 9000}
