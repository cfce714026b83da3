name: turned_obstacles
description: Stack green on red among obstacles at any pose, a tilted ramp, a lying cylinder, a floating sphere and a lid turned about x; without interference.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
blocks:
  red:   {size: 0.05, color: red,   position: [0.45, -0.25], mass: 0.1}
  green: {size: 0.05, color: green, position: [0.50,  0.25], mass: 0.1}
obstacles:
  # rpy: fixed-axis roll, pitch, yaw [rad], as URDF; orientation: a quaternion [x, y, z, w].
  ramp: {shape: box, size: [0.30, 0.04, 0.20], position: [0.62, 0.0], rpy: [0.5, 0.0, 0.3], color: gray}
  log:  {shape: cylinder, radius: 0.03, height: 0.30, position: [0.30, 0.42], rpy: [0.0, 1.5708, 0.4]}
  ball: {shape: sphere, radius: 0.05, position: [0.70, -0.30, 0.25], color: pink}
  lid:  {shape: box, size: [0.20, 0.20, 0.02], position: [0.25, -0.45, 0.30], orientation: [0.2, 0.0, 0.0, 1.0]}
goal:
  - on green red
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
