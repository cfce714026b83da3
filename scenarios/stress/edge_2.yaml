name: edge_2
description: Put 4 blocks into a region 0.75 m from the robot base and 3 into one near it (seed 2).
seed: 2
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.379, -0.241], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.373, 0.160], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.537, 0.068], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.365, -0.080], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.314, 0.095], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.552, -0.040], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.520, -0.147], mass: 0.1}
regions:
  far: {center: [0.719, -0.202], size: [0.26, 0.22]}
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
