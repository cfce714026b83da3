name: near_1
description: Build a tower of 4 whose other blocks stand 10 cm from its base and each other (seed 1).
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.508, 0.047], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.604, 0.089], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.519, 0.151], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.424, 0.109], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
