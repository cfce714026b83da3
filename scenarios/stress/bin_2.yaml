name: bin_2
description: Put 4 blocks into a 41 x 16 cm bin behind a 12 cm wall (seed 2).
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.318, -0.148], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.510, -0.042], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.503, 0.108], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.522, -0.210], mass: 0.1}
obstacles:
  wall: {shape: box, size: [0.289, 0.02, 0.124], position: [0.478, 0.250], color: gray}
regions:
  bin: {center: [0.478, 0.347], size: [0.409, 0.164]}
goal:
  - in b0 bin
  - in b1 bin
  - in b2 bin
  - in b3 bin
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
