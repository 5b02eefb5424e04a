# The report's pick-and-place example (examples/pick_place.yaml) with 10 mm zones: the arm rounds
# every intermediate point (above the pick, above the place, the ends of the lines back up)
# inside a 10 mm sphere instead of stopping there. It still stops exactly at the pick and the
# place (a grip or release needs the point) and at home. docs/trajectories.md compares the two.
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
  zone: 10                                # mm; 0 or fine = stop exactly (the default)
