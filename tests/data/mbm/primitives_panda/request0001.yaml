# From the hand up at the left to the hand down at the right, around the ball and the bar.
start_state:
  joint_state:
    name: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7, panda_finger_joint1, panda_finger_joint2]
    position: [0.9, -0.3, 0, -1.8, 0, 1.5, 0.785, 0.04, 0.04]
goal_constraints:
  - joint_constraints:
      - {joint_name: panda_joint1, position: -0.9}
      - {joint_name: panda_joint2, position: 0.3}
      - {joint_name: panda_joint3, position: 0.0}
      - {joint_name: panda_joint4, position: -2.2}
      - {joint_name: panda_joint5, position: 0.0}
      - {joint_name: panda_joint6, position: 2.5}
      - {joint_name: panda_joint7, position: 0.785}
