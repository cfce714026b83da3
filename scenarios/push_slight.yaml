name: push_slight
description: Push the crate into the left region; as the push starts, a person nudges the crate by 3 cm - slight, handled at the motion level.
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
  - when: {before: push crate left}
    do: {displace: crate, by: [0.03, -0.02]}
layout_jitter: 0.005
limits:
  time: 120
  scheduler_patience: 20
  planner_patience: 10
