name: tower12_near
description: Build a tower of 12 whose other blocks stand 10 cm from its base and each other (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.481, -0.028], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.393, 0.020], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.395, -0.080], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.483, -0.127], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.569, -0.075], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.566, 0.025], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.478, 0.072], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.549, 0.160], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.446, 0.169], mass: 0.1}
  b9: {size: 0.05, color: red, position: [0.352, 0.126], mass: 0.1}
  b10: {size: 0.05, color: green, position: [0.327, -0.156], mass: 0.1}
  b11: {size: 0.05, color: blue, position: [0.412, -0.215], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
  - on b4 b3
  - on b5 b4
  - on b6 b5
  - on b7 b6
  - on b8 b7
  - on b9 b8
  - on b10 b9
  - on b11 b10
layout_jitter: 0.005
limits:
  time: 600
  scheduler_patience: 20
  planner_patience: 10
