name: bin_3
description: Put 3 blocks into a 46 x 14 cm bin behind a 12 cm wall (seed 3).
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.351, 0.022], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.336, -0.105], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.465, -0.091], mass: 0.1}
obstacles:
  wall: {shape: box, size: [0.288, 0.02, 0.119], position: [0.455, 0.250], color: gray}
regions:
  bin: {center: [0.455, 0.337], size: [0.458, 0.144]}
goal:
  - in b0 bin
  - in b1 bin
  - in b2 bin
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
