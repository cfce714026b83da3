name: tower_10
description: Stack b1 on b0, b2 on b1, ... up to b9, a tower of 10 5 cm blocks; when the robot is about to grasp b6, b5, the tower's top then, is put back where it started (middle).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.420, 0.280], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.350, -0.270], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.460, -0.270], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.570, -0.270], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.680, -0.270], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.350, -0.160], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.460, -0.160], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.570, -0.160], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.680, -0.160], mass: 0.1}
  b9: {size: 0.05, color: red, position: [0.350, -0.050], mass: 0.1}
goal:
  - on b1 b0
  - on b2 b1
  - on b3 b2
  - on b4 b3
  - on b5 b4
  - on b6 b5
  - on b7 b6
  - on b8 b7
  - on b9 b8
interference:
  - when: {before: pick b6}
    do: {restore: b5}
layout_jitter: 0.005
limits:
  time: 600
  scheduler_patience: 20
  planner_patience: 10
