name: sweep_0
description: A tower while a forearm sweeps across the table at 0.56 m/s, 22 cm up, as the first block is carried.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.417, -0.275], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.354, 0.188], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.578, 0.064], mass: 0.1}
obstacles:
  arm: {shape: box, size: [0.34, 0.09, 0.09], position: [0.57, 0.62, 0.22], color: pink}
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
    do: {move: arm, to: [0.57, -0.62, 0.22], speed: 0.56}
