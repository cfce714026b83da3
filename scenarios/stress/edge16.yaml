name: edge16
description: Put 6 blocks into a region 0.75 m from the robot base and 10 into one near it (seed 0).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.340, -0.150], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.340, -0.050], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.340, 0.050], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.340, 0.150], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.430, -0.150], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.430, -0.050], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.430, 0.050], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.430, 0.150], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.520, -0.150], mass: 0.1}
  b9: {size: 0.05, color: red, position: [0.520, -0.050], mass: 0.1}
  b10: {size: 0.05, color: green, position: [0.520, 0.050], mass: 0.1}
  b11: {size: 0.05, color: blue, position: [0.520, 0.150], mass: 0.1}
  b12: {size: 0.05, color: yellow, position: [0.610, -0.150], mass: 0.1}
  b13: {size: 0.05, color: purple, position: [0.610, -0.050], mass: 0.1}
  b14: {size: 0.05, color: orange, position: [0.610, 0.050], mass: 0.1}
  b15: {size: 0.05, color: cyan, position: [0.610, 0.150], mass: 0.1}
regions:
  far: {center: [0.750, -0.024], size: [0.26, 0.22]}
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
  - in b9 near
  - in b10 near
  - in b11 near
  - in b12 near
  - in b13 near
  - in b14 near
  - in b15 near
layout_jitter: 0.005
limits:
  time: 600
  scheduler_patience: 20
  planner_patience: 10
