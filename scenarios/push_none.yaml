name: push_none
description: Push the large orange crate (10 cm, too large for the open fingers) into the left region, without interference.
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
regions:
  left: {center: [0.45, 0.28], size: [0.22, 0.22]}
goal:
  - in crate left
layout_jitter: 0.005
limits:
  time: 120
  scheduler_patience: 20
  planner_patience: 10
