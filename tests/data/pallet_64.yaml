# Palletizing at scale: 64 boxes, a 4 x 4 x 4 stack on the infeed unloaded onto a 4 x 4 x 4
# pallet, top layer first. A long plan (several minutes of cycle) for the memory a plan holds
# (tests/unit/plan_samples_test.cpp, bench/plan_bench.cpp).
robot: seed6r
units: {length: mm, angle: deg}
home: [0, 0, 0, 0, 0, 0]
frames:
  pallet: {xyz: [-60, 130, 0], rpy: [0, 0, 30]}
objects:
  - name: box
    size: [15, 15, 15]
    at: {xyz: [140, -60, 0], rpy: [180, 0, 0]}
    pattern: {rows: 4, columns: 4, layers: 4, pitch: [25, 25, 15]}
tasks:
  - name: palletize
    pick: box
    place: {xyz: [0, 0, 0], rpy: [180, 0, 0], frame: pallet}
    pallet: {rows: 4, columns: 4, layers: 4, pitch: [25, 25, 15]}
    approach: 40
motion:
  joint:   {profile: lspb, speed: 0.8, blend: 0.2}
  linear:  {profile: lspb, speed: 150}
  gripper: {close: 0.4, open: 0.4}
