name: stack_reverse_tower
description: Turn the tower red-green-blue upside down, so that blue is at the bottom; red is twisted once green is on blue. Thinking is charged by the cost model.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  red:    {size: 0.05, color: red, position: [0.50, -0.15], mass: 0.15, friction: 1.0}
  green:  {size: 0.05, color: green, on: red}
  blue:   {size: 0.05, color: blue, on: green}
  orange: {size: 0.04, color: [0.9, 0.5, 0.1], position: [0.45, 0.20], yaw: 0.785}
goal:
  - on-table blue
  - on green blue
  - on red green
interference:
  - when: {after: place green blue}
    do: {displace: red, by: [0.03, 0.0, 0.5]}   # x, y offset [m] and a turn [rad]
layout_jitter: 0.005
limits:
  time: 400
  scheduler_patience: 20
  planner_patience: 10
clock: model
