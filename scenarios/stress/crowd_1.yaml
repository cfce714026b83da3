name: crowd_1
description: Build a tower of 4 from 6 blocks standing in two rows 6.8 cm apart (seed 1).
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.389, -0.004], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.389, 0.064], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.389, 0.132], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.509, -0.004], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.509, 0.064], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.509, 0.132], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
