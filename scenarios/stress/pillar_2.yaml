name: pillar_2
description: Build a tower of 2 from 5 blocks standing around a 29 cm pillar (seed 2).
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.529, 0.098], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.373, 0.060], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.360, -0.100], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.508, -0.161], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.613, -0.040], mass: 0.1}
obstacles:
  pillar: {shape: cylinder, radius: 0.045, height: 0.289, position: [0.477, -0.029], color: gray}
goal:
  - on b1 b0
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
