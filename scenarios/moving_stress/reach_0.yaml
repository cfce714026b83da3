name: reach_0
description: A tower while a hand reaches in at 0.27 m/s and holds 1.0 s, as the first block is carried.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.501, -0.017], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.398, -0.131], mass: 0.1}
obstacles:
  hand: {shape: box, size: [0.10, 0.10, 0.10], position: [0.90, 0.12, 0.19], color: pink}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
interference:
  - when: {before: move_hold b1 b0}
    do: {reach: hand, to: [0.59, 0.12, 0.19], speed: 0.27, hold: 1.0}
