name: rearrange_12
description: Put the even blocks into left and the odd ones into right, 12 blocks in all; b11 is put onto b0 at the start (heavy).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  b0: {size: 0.05, color: red, position: [0.340, -0.165], mass: 0.1}
  b1: {size: 0.05, color: green, position: [0.340, -0.055], mass: 0.1}
  b2: {size: 0.05, color: blue, position: [0.340, 0.055], mass: 0.1}
  b3: {size: 0.05, color: yellow, position: [0.340, 0.165], mass: 0.1}
  b4: {size: 0.05, color: purple, position: [0.450, -0.165], mass: 0.1}
  b5: {size: 0.05, color: orange, position: [0.450, -0.055], mass: 0.1}
  b6: {size: 0.05, color: cyan, position: [0.450, 0.055], mass: 0.1}
  b7: {size: 0.05, color: magenta, position: [0.450, 0.165], mass: 0.1}
  b8: {size: 0.05, color: white, position: [0.560, -0.165], mass: 0.1}
  b9: {size: 0.05, color: red, position: [0.560, -0.055], mass: 0.1}
  b10: {size: 0.05, color: green, position: [0.560, 0.055], mass: 0.1}
  b11: {size: 0.05, color: blue, position: [0.560, 0.165], mass: 0.1}
regions:
  left:  {center: [0.38,  0.37], size: [0.26, 0.26]}
  right: {center: [0.38, -0.37], size: [0.26, 0.26]}
goal:
  - in b0 left
  - in b1 right
  - in b2 left
  - in b3 right
  - in b4 left
  - in b5 right
  - in b6 left
  - in b7 right
  - in b8 left
  - in b9 right
  - in b10 left
  - in b11 right
interference:
  - when: start
    do: {put: b11, on: b0}
layout_jitter: 0.005
limits:
  time: 480
  scheduler_patience: 20
  planner_patience: 10
