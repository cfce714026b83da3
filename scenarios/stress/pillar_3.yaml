name: pillar_3
description: Build a tower of 3 from 5 blocks standing around a 32 cm pillar (seed 3).
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.387, 0.071], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.326, -0.084], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.455, -0.190], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.595, -0.100], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.553, 0.061], mass: 0.1}
obstacles:
  pillar: {shape: cylinder, radius: 0.040, height: 0.316, position: [0.463, -0.049], color: gray}
goal:
  - on b1 b0
  - on b2 b1
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
