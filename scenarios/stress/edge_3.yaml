name: edge_3
description: Put 4 blocks into a region 0.71 m from the robot base and 3 into one near it (seed 3).
seed: 3
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.470, 0.028], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.453, 0.224], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.372, 0.077], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.316, 0.218], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.426, -0.239], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.305, -0.133], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.544, -0.137], mass: 0.1}
regions:
  far: {center: [0.690, -0.176], size: [0.26, 0.22]}
  near: {center: [0.380, 0.370], size: [0.26, 0.26]}
goal:
  - in b0 far
  - in b1 far
  - in b2 far
  - in b3 far
  - in b4 near
  - in b5 near
  - in b6 near
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
