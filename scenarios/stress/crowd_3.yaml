name: crowd_3
description: Build a tower of 4 from 8 blocks standing in two rows 7.8 cm apart (seed 3).
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.399, -0.000], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.399, 0.078], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.399, 0.156], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.399, 0.234], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.519, -0.000], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.519, 0.078], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.519, 0.156], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.519, 0.234], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
