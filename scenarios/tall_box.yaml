name: tall_box
description: Stack cyan on yellow and purple on cyan, carrying cyan over a 26 cm box that stands between the blocks; without interference.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  yellow: {size: 0.05, color: yellow, position: [0.58, -0.22], mass: 0.1}
  cyan:   {size: 0.05, color: cyan,   position: [0.40,  0.28], mass: 0.1}
  purple: {size: 0.05, color: purple, position: [0.55,  0.30], mass: 0.1}
obstacles:
  # Beside it the place's descent needs the arm's other elbow (the shoulder turned away, the
  # elbow swung over the box): IK's nearest answer swings the forearm through it.
  pillar: {shape: box, size: [0.26, 0.26, 0.26], position: [0.48, 0.02], color: gray}
goal:
  - on cyan yellow
  - on purple cyan
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
