# The shelf of examples/shelf_cell.yaml (a top and two sides, open towards the robot), as a
# routing problem: from the tool level inside it where the cube stood out to above the place
# beside the robot. The straight move turns joint 1 with the wrist still in the shelf, through
# its left side: the way out is back along the opening first. Used by
# tests/unit/route_timing_test.cpp and bench/route_bench.cpp (the move "movej 'above_place'").
robot: seed6r
units: {length: mm, angle: deg}
table: {z: -20}
home: [0, 0, 0, 0, 0, 0]
poses:
  in_shelf:    {xyz: [260, 0, 0], rpy: [0, 90, 0]}
  above_place: {xyz: [0, 170, 80], rpy: [180, 0, 90]}
obstacles:
  - {name: shelf_left,  box: [100, 10, 60],  at: {xyz: [280, 45, -20]}}
  - {name: shelf_right, box: [100, 10, 60],  at: {xyz: [280, -45, -20]}}
  - {name: shelf_top,   box: [100, 100, 10], at: {xyz: [280, 0, 40]}}
program:
  - movej: in_shelf
  - movej: above_place
motion:
  joint: {profile: lspb, speed: 0.5}
planning: {avoid_collisions: false}
