name: cross_1
description: A tower while a forearm slides in along x at 0.50 m/s through the blocks' middle and holds 3.3 s, as the first block is carried.
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.401, -0.015], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.591, -0.041], mass: 0.1}
obstacles:
  arm: {shape: box, size: [0.30, 0.08, 0.08], position: [0.84, -0.03, 0.19], color: pink}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
interference:
  - when: {before: move_hold b1 b0}
    do: {reach: arm, to: [0.52, -0.03], speed: 0.50, hold: 3.3}
