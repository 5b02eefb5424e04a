# A post between pick and place (docs/collision.md): pick the 20 mm cube at (170, 0, 0) mm and
# place it at (0, 170, 0) mm; a 30 x 30 mm post stands on the table at 45 degrees between them.
# The approach is high enough (100 mm) that the joint move from above the pick to above the
# place swings the arm, the tool and the held cube over the post: `pickplace plan` checks every
# sample and the motion between them and reports the closest approach (clearance_m).
robot: seed6r
units: {length: mm, angle: deg}
table: {z: -20}
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
obstacles:
  - {name: post, box: [30, 30, 60], at: {xyz: [120, 120, -20]}}   # x, y, height; on the table
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 100
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
  gripper: {close: 0.5, open: 0.5}
