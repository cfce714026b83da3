name: rearrange_noisy
description: Rearrange with noisy position sensing on a computer half as fast; yellow is moved elsewhere at 10 s and purple is dropped into the right region once blue is there.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
blocks:
  red:    {size: 0.05, color: red,    position: [0.35,  0.00]}
  green:  {size: 0.05, color: green,  position: [0.50,  0.08]}
  blue:   {size: 0.05, color: blue,   position: [0.64, -0.10]}
  yellow: {size: 0.05, color: yellow, position: [0.50, -0.10]}
  purple: {size: 0.05, color: purple, position: [0.65,  0.12]}
regions:
  left:  {center: [0.45,  0.30], size: [0.20, 0.20]}
  right: {center: [0.45, -0.30], size: [0.20, 0.20]}
goal:
  - in red left
  - in green left
  - in blue right
  - in yellow right
interference:
  - when: {at: 10.0}
    do: {put: yellow, at: [0.35, 0.14]}   # a table point: the plan's grasp of yellow must move
  - when: {after: place blue right}
    do: {put: purple, in: right}          # takes room yellow was going to use
sensing:
  position_noise: 0.002                   # 2 mm std on every measured position
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
compute_scale: 2.0                        # planning costs twice its measured time
