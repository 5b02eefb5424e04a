# Three objects, three tasks in sequence: a red cube to the place position, then a blue cube
# stacked on it, then a flat lid on the blue cube (place: {on: ...} stacks on an object where it
# is when the task runs). A 40 mm tool (TCP 40 mm beyond the flange along its z axis).
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 40], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - {name: red,  size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
  - {name: blue, size: [20, 20, 20], at: {xyz: [150, -80, 0]}}
  - {name: lid,  size: [24, 24, 8],  at: {xyz: [120, 100, -12]}}
tasks:
  - {pick: red,  place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}}
  - {pick: blue, place: {on: red}}
  - name: put the lid on
    pick: lid
    place: {on: blue}
    approach: {pick: 30, place: 60}
motion:
  joint:   {profile: quintic, speed: 0.6}
  linear:  {profile: scurve, speed: 120}
  gripper: {close: 0.3, open: 0.3}
