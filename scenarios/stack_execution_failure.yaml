name: stack_execution_failure
description: Stack green on red and blue on green; a hand hovers over green as it is grasped and over blue at 25 s, so those grasps fail and are retried.
seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
blocks:
  red:    {size: 0.05, color: red,    position: [0.50, -0.20]}
  green:  {size: 0.05, color: green,  position: [0.40,  0.15]}
  blue:   {size: 0.05, color: blue,   position: [0.60,  0.15], yaw: 0.3}
  yellow: {size: 0.05, color: yellow, position: [0.35, -0.35]}
goal:
  - on green red
  - on blue green
interference:
  - when: {before: pick green}          # the first grasp of green closes on nothing
    do: {block: green, for: 3.0}
  - when: {at: 25.0}                    # simulated seconds after execution started
    do: {block: blue, for: 2.0}
layout_jitter: 0.005
limits:
  time: 300
  scheduler_patience: 20
  planner_patience: 10
