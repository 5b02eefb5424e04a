name: tiny
units: {length: m, angle: rad}
joints:
  - {alpha: 0, a: 0, d: 0.1, min: -3, max: 3}
