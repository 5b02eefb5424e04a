p: &p {xyz: [1, 2, 3]}
q: *p
robot: seed6r
robot: ur5
