name: push_and_place_none
description: "Push and pick and place together: the crate (10 cm, too large to grasp) stands in the small right region, where green must go; pushing it into the left region clears the way for green's place."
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
  crate: {size: 0.10, color: orange, position: [0.45, -0.26], mass: 0.3}
  green: {size: 0.05, color: green, position: [0.30, 0.05], mass: 0.1}
regions:
  left: {center: [0.45, 0.28], size: [0.22, 0.22]}
  right: {center: [0.45, -0.26], size: [0.13, 0.13]}
goal:
  - in crate left
  - in green right
layout_jitter: 0.005
limits:
  time: 180
  scheduler_patience: 20
  planner_patience: 10
