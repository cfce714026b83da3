name: near_0
description: Build a tower of 6 whose other blocks stand 9 cm from its base and each other (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.473, -0.013], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.456, 0.080], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.384, 0.019], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.402, -0.074], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.490, -0.105], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.561, -0.044], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
  - on b4 b3
  - on b5 b4
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
