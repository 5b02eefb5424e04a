robot: ur5
units: {length: m, angle: rad}
objects: [{name: a, size: [0.02, 0.02, 0.02], at: {xyz: [0.17, 0, 0]}}]
tasks:
  - {pick: a, place: {xyz: [0, 0.17, 0]}}
