name: near_2
description: Build a tower of 5 whose other blocks stand 10 cm from its base and each other (seed 2).
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.487, 0.019], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.540, 0.102], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.441, 0.106], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.389, 0.023], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.435, -0.064], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
  - on b4 b3
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
