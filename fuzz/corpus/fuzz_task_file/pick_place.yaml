# The report's pick-and-place example: pick a 20 mm cube at (170, 0, 0) mm and place it at
# (0, 170, 0) mm, the tool pointing straight down, with a 50 mm approach. No tool offset: the
# TCP is the flange, as in the report.
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
  gripper: {close: 0.5, open: 0.5}
