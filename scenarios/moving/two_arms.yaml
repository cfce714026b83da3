name: two_arms
description: Stack blue on green on red while two people reach in at once, one from each side of the table, across the carried block's path and over the tower, hold there and withdraw.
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
  blue:   {size: 0.05, color: blue,   position: [0.35,  0.25], mass: 0.1}
obstacles:
  # Two forearms resting at the table's sides.
  left:  {shape: box, size: [0.08, 0.30, 0.08], position: [0.55, 0.62, 0.22], color: pink}
  right: {shape: box, size: [0.08, 0.30, 0.08], position: [0.62, -0.62, 0.24], color: pink}
goal:
  - on green red
  - on blue green
interference:
  - when: {before: move_hold green red}
    do: {reach: left, to: [0.55, 0.12, 0.22], speed: 0.4, hold: 1.5}
  - when: {before: move_hold green red}
    do: {reach: right, to: [0.62, -0.30, 0.24], speed: 0.4, hold: 2.0}
  - when: {before: move_hold blue green}
    do: {reach: left, to: [0.50, 0.05, 0.26], speed: 0.4, hold: 1.5}
  - when: {before: move_hold blue green}
    do: {reach: right, to: [0.55, -0.38, 0.28], speed: 0.4, hold: 1.0}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
