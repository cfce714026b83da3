name: reach_3
description: A tower while a hand reaches in at 0.41 m/s and holds 1.0 s, as the first block is carried.
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.414, -0.003], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.515, 0.151], mass: 0.1}
obstacles:
  hand: {shape: box, size: [0.09, 0.09, 0.09], position: [0.90, 0.19, 0.16], color: pink}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
interference:
  - when: {before: move_hold b1 b0}
    do: {reach: hand, to: [0.56, 0.19, 0.16], speed: 0.41, hold: 1.0}
