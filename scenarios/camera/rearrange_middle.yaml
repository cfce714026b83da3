name: camera_rearrange_middle
description: Put red and green into left and blue and yellow into right; red is put back where it started right after it is placed (middle). Seen by a camera reading ArUco markers.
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
  left:  {center: [0.45,  0.30], size: [0.20, 0.20]}
  right: {center: [0.45, -0.30], size: [0.20, 0.20]}
goal:
  - in red left
  - in green left
  - in blue right
  - in yellow right
interference:
  # The order of the subtasks is the planner's choice here, so the event follows the place itself:
  # red is taken out of its region again before the robot grasps its next block.
  - when: {after: place red left}
    do: {restore: red}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
sensing: {mode: camera}
