name: crowd_2
description: Build a tower of 5 from 8 blocks standing in two rows 7.9 cm apart (seed 2).
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.399, -0.085], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.399, -0.005], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.399, 0.074], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.399, 0.153], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.519, -0.085], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.519, -0.005], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.519, 0.074], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.519, 0.153], mass: 0.1}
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
