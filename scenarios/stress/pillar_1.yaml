name: pillar_1
description: Build a tower of 2 from 3 blocks standing around a 34 cm pillar (seed 1).
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.407, -0.189], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.616, -0.126], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.456, 0.024], mass: 0.1}
obstacles:
  pillar: {shape: cylinder, radius: 0.034, height: 0.336, position: [0.493, -0.097], color: gray}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
