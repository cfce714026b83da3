name: sweep_3
description: A tower while a forearm sweeps across the table at 0.43 m/s, 24 cm up, as the first block is carried.
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.409, 0.181], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.496, -0.244], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.458, -0.013], mass: 0.1}
obstacles:
  arm: {shape: box, size: [0.26, 0.08, 0.08], position: [0.48, -0.62, 0.24], color: pink}
goal:
  - on b1 b0
  - on b2 b1
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
interference:
  - when: {before: move_hold b1 b0}
    do: {move: arm, to: [0.48, 0.62, 0.24], speed: 0.43}
