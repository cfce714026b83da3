name: cross_0
description: A tower while a forearm slides in along x at 0.49 m/s through the blocks' middle and holds 2.2 s, as the first block is carried.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.514, -0.284], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.477, 0.088], mass: 0.1}
obstacles:
  arm: {shape: box, size: [0.30, 0.08, 0.08], position: [0.84, -0.10, 0.19], color: pink}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
interference:
  - when: {before: move_hold b1 b0}
    do: {reach: arm, to: [0.55, -0.10], speed: 0.49, hold: 2.2}
