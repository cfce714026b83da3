name: edge_0
description: Put 6 blocks into a region 0.75 m from the robot base and 3 into one near it (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.541, -0.150], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.392, 0.214], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.321, 0.161], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.441, -0.254], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.439, -0.097], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.603, 0.202], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.406, 0.014], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.582, 0.069], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.503, 0.255], mass: 0.1}
regions:
  far: {center: [0.740, -0.145], size: [0.26, 0.22]}
  near: {center: [0.380, 0.370], size: [0.26, 0.26]}
goal:
  - in b0 far
  - in b1 far
  - in b2 far
  - in b3 far
  - in b4 far
  - in b5 far
  - in b6 near
  - in b7 near
  - in b8 near
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
