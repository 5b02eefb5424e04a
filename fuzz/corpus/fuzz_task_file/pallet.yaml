# Palletizing: a stack of four boxes (2 columns x 2 layers) on the infeed is unloaded from the
# top onto a 2 x 2 pallet in a work-object frame turned 30 degrees about z. The object pattern
# makes box1..box4, numbered in pick order (top layer first); the pallet pattern makes one task
# per slot, bottom layer first, rows along the pallet frame's x, columns along its y.
robot: seed6r
units: {length: mm, angle: deg}
home: [0, 0, 0, 0, 0, 0]
frames:
  pallet: {xyz: [-40, 150, 0], rpy: [0, 0, 30]}
poses:
  clear: {joints: [45, 0, 0, 0, 0, 0]}     # a joint pose the arm passes between pick and place
objects:
  - name: box
    size: [20, 20, 20]
    at: {xyz: [160, -40, 0], rpy: [180, 0, 0]}
    pattern: {rows: 1, columns: 2, layers: 2, pitch: [0, 30, 20]}
tasks:
  - name: palletize
    pick: box
    place: {xyz: [0, 0, 0], rpy: [180, 0, 0], frame: pallet}
    pallet: {rows: 2, columns: 2, layers: 1, pitch: [35, 35]}
    approach: 40
    via: [clear]
motion:
  joint:   {profile: lspb, speed: 0.8, blend: 0.2}   # the report's LSPB: blend 0.2 of each move
  linear:  {profile: lspb, speed: 150}
  gripper: {close: 0.4, open: 0.4}
