name: reach_1
description: A tower while a hand reaches in at 0.50 m/s and holds 2.4 s, as the first block is carried.
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.354, -0.187], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.564, -0.254], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.400, 0.078], mass: 0.1}
obstacles:
  hand: {shape: box, size: [0.08, 0.08, 0.08], position: [0.90, -0.15, 0.14], color: pink}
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
    do: {reach: hand, to: [0.52, -0.15, 0.14], speed: 0.50, hold: 2.4}
