name: camera_top_side_nudge
description: As top_nudge, with a second camera from the side of the table; blue is nudged by (+3, +4) cm under the hovering hand, which hides it from the top camera only.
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
  green:  {size: 0.05, color: green,  position: [0.40,  0.15], mass: 0.1}
  blue:   {size: 0.05, color: blue,   position: [0.60,  0.15], yaw: 0.3, mass: 0.1}
  yellow: {size: 0.05, color: yellow, position: [0.35, -0.35], mass: 0.1}
goal:
  - on green red
  - on blue green
interference:
  - when: {before: pick blue}           # the moment the robot starts to grasp blue
    do: {displace: blue, by: [0.03, 0.04]}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
sensing:
  mode: camera
  cameras:
    - {eye: [0.45, 0.0, 1.35], target: [0.45, 0.0, 0.0], fov: 55}
    - {eye: [0.45, -1.0, 0.5], target: [0.45, 0.0, 0.05]}
