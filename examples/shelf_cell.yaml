# Picking from a shelf (docs/collision.md): a 40 mm cube stands on the table inside a shelf, a
# box with a top and two sides, open towards the robot. The tool comes level (tool z along +x)
# in front of the shelf, reaches in under the top and between the sides, draws the cube out and
# places it tool-down beside the robot. `pickplace plan` checks the arm, the flange and the held
# cube against the shelf and the table at every sample and between samples; `plan --json` says
# how close they came (clearance_m).
robot: seed6r
units: {length: mm, angle: deg}
table: {z: -20}
poses:
  in_front:    {xyz: [140, 0, 0], rpy: [0, 90, 0]}   # the held cube clear of the shelf
  pick:        {xyz: [260, 0, 0], rpy: [0, 90, 0]}   # the cube's face towards the robot
  above_place: {xyz: [0, 170, 80], rpy: [180, 0, 90]}
  place:       {xyz: [0, 170, 20], rpy: [180, 0, 90]}
objects:
  - {name: cube, size: [40, 40, 40], at: pick}
obstacles:  # the shelf: x 230..330 mm, y -50..50 mm, 50 mm high; open at x = 230 and 330
  - {name: shelf_left,  box: [100, 10, 60],  at: {xyz: [280, 45, -20]}}
  - {name: shelf_right, box: [100, 10, 60],  at: {xyz: [280, -45, -20]}}
  - {name: shelf_top,   box: [100, 100, 10], at: {xyz: [280, 0, 40]}}
program:
  - movej: in_front
  - movel: pick
    speed: 50
  - grip: cube
  - movel: in_front
    speed: 50
  - movej: above_place
  - movel: place
  - release
  - movel: above_place
  - movej: home
planning: {clearance: 3}  # mm: the path routed round the table into the shelf keeps 3 mm
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
  gripper: {close: 0.5, open: 0.5}
