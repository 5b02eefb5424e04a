# The report's example with a post (an object never picked, the form before `obstacles:`) on
# the arc from pick to place: the straight joint move above the place runs the held cube into
# it. Used by tests/unit/ptp_routing_test.cpp (which moves the post and adds lines) and
# tests/unit/route_timing_test.cpp (the move "above place").
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
  - {name: post, size: [30, 30, 80], at: {xyz: [120, 120, 80], rpy: [180, 0, 0]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
motion:
  joint: {profile: lspb, speed: 0.5}
