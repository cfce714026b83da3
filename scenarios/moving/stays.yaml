name: stays
description: Stack green on red; as the robot sets off with green, a person's forearm comes into its path and stays there for 12 s before it withdraws.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  red:    {size: 0.05, color: red,    position: [0.50, -0.20], mass: 0.1}
  green:  {size: 0.05, color: green,  position: [0.45,  0.20], mass: 0.1}
obstacles:
  # A person's forearm, resting at the far edge of the table.
  arm: {shape: box, size: [0.30, 0.08, 0.08], position: [0.84, 0.0, 0.20], color: pink}
goal:
  - on green red
interference:
  - when: {before: move_hold green red}
    do: {reach: arm, to: [0.55, 0.0], speed: 0.4, hold: 12.0}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
