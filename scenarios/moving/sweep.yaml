name: sweep
description: Stack green on red while a person's forearm sweeps across the whole table, through the path of the carried block, and on to the far side, where it stays.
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
  # A forearm reaching in from the far side, held at the table's left edge until it sweeps.
  arm: {shape: box, size: [0.30, 0.08, 0.08], position: [0.55, 0.62, 0.20], color: pink}
goal:
  - on green red
interference:
  - when: {before: move_hold green red}
    do: {move: arm, to: [0.55, -0.62, 0.20], speed: 0.5}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
