name: reach_2
description: A tower while a hand reaches in at 0.25 m/s and holds 1.1 s, as the first block is carried.
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.439, 0.149], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.447, -0.098], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.597, -0.130], mass: 0.1}
obstacles:
  hand: {shape: box, size: [0.08, 0.08, 0.08], position: [0.90, -0.14, 0.12], color: pink}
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
    do: {reach: hand, to: [0.58, -0.14, 0.12], speed: 0.25, hold: 1.1}
