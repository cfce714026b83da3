name: camera_top_nudge
description: Stack green on red and blue on green, seen by a camera straight above the table; blue is nudged by (+3, +4) cm as its pick starts, under the hovering hand.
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
  camera: {eye: [0.45, 0.0, 1.35], target: [0.45, 0.0, 0.0], fov: 55}
