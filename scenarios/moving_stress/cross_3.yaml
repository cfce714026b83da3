name: cross_3
description: A tower while a forearm slides in along x at 0.35 m/s through the blocks' middle and holds 3.1 s, as the first block is carried.
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.570, 0.091], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.600, 0.289], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.385, -0.178], mass: 0.1}
obstacles:
  arm: {shape: box, size: [0.30, 0.08, 0.08], position: [0.84, 0.06, 0.18], color: pink}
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
    do: {reach: arm, to: [0.50, 0.06], speed: 0.35, hold: 3.1}
