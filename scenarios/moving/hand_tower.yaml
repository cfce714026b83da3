name: hand_tower
description: Stack green on red; as the robot sets off with green, a person's hand reaches in over red, stays 3 s and withdraws.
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
  # A person's flat hand and forearm, resting at the far edge of the table.
  hand: {shape: box, size: [0.30, 0.09, 0.05], position: [0.84, -0.20, 0.095], color: pink}
goal:
  - on green red
interference:
  - when: {before: move_hold green red}
    do: {reach: hand, to: [0.60, -0.20], speed: 0.3, hold: 3.0}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
