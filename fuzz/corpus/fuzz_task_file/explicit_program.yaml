# The explicit program form: the moves a task expands into, written out by hand, with named
# poses and per-move speeds, as on a teach pendant.
robot: seed6r
units: {length: mm, angle: deg}
home: [0, 0, 0, 0, 0, 0]
poses:
  above_pick:  {xyz: [170, 0, 50], rpy: [180, 0, 0], branch: front/up/noflip}
  pick:        {xyz: [170, 0, 0]}                     # rpy defaults to the tool pointing down
  above_place: {xyz: [0, 170, 60]}
  place:       {xyz: [0, 170, 0]}
objects:
  - {name: cube, size: [20, 20, 20], at: pick}
program:
  - movej: above_pick
  - movel: pick
    speed: 50                   # mm/s for this move only
  - grip: cube                  # the simulation checks the TCP is at the cube's grasp frame
  - movel: above_pick
  - movej: above_place
    profile: quintic
    speed: 0.8                  # fraction of the joint limits
  - movel: place
  - release
  - wait: 0.2
  - movel: above_place
  - movej: home
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
  gripper: {close: 0.5, open: 0.5}
