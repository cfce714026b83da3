name: edge_1
description: Put 6 blocks into a region 0.73 m from the robot base and 3 into one near it (seed 1).
seed: 1
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.318, -0.259], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.488, -0.182], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.332, 0.140], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.446, 0.233], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.531, -0.083], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.580, 0.085], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.438, 0.038], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.566, 0.202], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.371, -0.042], mass: 0.1}
regions:
  far: {center: [0.728, -0.090], size: [0.26, 0.22]}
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
