name: pillar_0
description: Build a tower of 3 from 4 blocks standing around a 27 cm pillar (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.462, 0.144], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.363, -0.004], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.511, -0.103], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.610, 0.046], mass: 0.1}
obstacles:
  pillar: {shape: cylinder, radius: 0.039, height: 0.270, position: [0.486, 0.021], color: gray}
goal:
  - on b1 b0
  - on b2 b1
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
