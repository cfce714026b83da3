name: bin_1
description: Put 2 blocks into a 49 x 15 cm bin behind a 18 cm wall (seed 1).
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.431, 0.083], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.309, 0.159], mass: 0.1}
obstacles:
  wall: {shape: box, size: [0.249, 0.02, 0.176], position: [0.454, -0.250], color: gray}
regions:
  bin: {center: [0.454, -0.341], size: [0.495, 0.152]}
goal:
  - in b0 bin
  - in b1 bin
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
