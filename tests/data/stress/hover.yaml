name: hover
description: b5 stands 8 cm from b0; a hand hovering over b5 with its fingers toward b0 cannot descend, a fresh approach turned a quarter can (a state near_0 reaches).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.480, -0.017], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.340, 0.200], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.557, -0.040], mass: 0.1}
goal:
  - on b5 b4
limits:
  time: 120
