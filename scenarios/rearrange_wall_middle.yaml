name: rearrange_wall_middle
description: Put red and green into the left bin and blue and yellow into the right one, over the 18 cm walls of the bins; red is put back where it started once in its region (middle).
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  red:    {size: 0.05, color: red,    position: [0.35,  0.00], mass: 0.1}
  green:  {size: 0.05, color: green,  position: [0.50,  0.08], mass: 0.1}
  blue:   {size: 0.05, color: blue,   position: [0.64, -0.10], mass: 0.1}
  yellow: {size: 0.05, color: yellow, position: [0.50, -0.10], mass: 0.1}
  purple: {size: 0.05, color: purple, position: [0.65,  0.12], mass: 0.1}
regions:
  left:  {center: [0.45,  0.33], size: [0.20, 0.26]}
  right: {center: [0.45, -0.33], size: [0.20, 0.26]}
obstacles:
  # The inner wall of each bin, between it and the blocks: every straight line into a bin
  # crosses one.
  left_wall:  {shape: box, size: [0.30, 0.02, 0.18], position: [0.45,  0.185], color: gray}
  right_wall: {shape: box, size: [0.30, 0.02, 0.18], position: [0.45, -0.185], color: gray}
goal:
  - in red left
  - in green left
  - in blue right
  - in yellow right
interference:
  # red is taken out of its region again before the robot grasps its next block.
  - when: {after: place red left}
    do: {restore: red}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
