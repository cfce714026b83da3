name: crowd_boxed
description: A tower of 4 from 6 blocks in two rows 7.5 cm apart; the tower grows 12 cm from b3 (stress suite, crowd seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.362, -0.049], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.362, 0.026], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.362, 0.100], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.482, -0.049], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.482, 0.026], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.482, 0.100], mass: 0.1}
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
