name: bin_0
description: Put 3 blocks into a 40 x 17 cm bin behind a 12 cm wall (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.533, 0.081], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.599, 0.182], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.301, 0.197], mass: 0.1}
obstacles:
  wall: {shape: box, size: [0.242, 0.02, 0.122], position: [0.493, -0.250], color: gray}
regions:
  bin: {center: [0.493, -0.351], size: [0.402, 0.173]}
goal:
  - in b0 bin
  - in b1 bin
  - in b2 bin
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
