name: push_heavy
description: "Push the crate into the left region; at the start a person sets green down in the way of the push - heavy: the push is infeasible and the TAMP Solver replans to move green first."
domain: ../pddl/push_blocks.pddl
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  crate: {size: 0.10, color: orange, position: [0.45, 0.0], mass: 0.3}
  green: {size: 0.05, color: green, position: [0.30, -0.25], mass: 0.1}
regions:
  left: {center: [0.45, 0.28], size: [0.22, 0.22]}
goal:
  - in crate left
interference:
  - when: start
    do: {put: green, at: [0.45, 0.13]}
layout_jitter: 0.005
limits:
  time: 120
  scheduler_patience: 20
  planner_patience: 10
