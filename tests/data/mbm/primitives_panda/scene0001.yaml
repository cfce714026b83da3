# Written for this project's tests in MotionBenchMaker's MoveIt format: a sphere and a
# cylinder lying along y (turned 90 degrees about x) between the start and the goal.
robot_model_name: panda
name: primitives
world:
  collision_objects:
    - id: ball
      primitives:
        - type: sphere
          dimensions: [0.08]
      primitive_poses:
        - position: [0.45, 0.0, 0.55]
          orientation: [0, 0, 0, 1]
    - id: bar
      primitives:
        - type: cylinder
          dimensions: [0.5, 0.03]
      primitive_poses:
        - position: [0.55, 0.0, 0.25]
          orientation: [0.7071067811865476, 0, 0, 0.7071067811865476]
    - id: floor
      primitives:
        - type: box
          dimensions: [1.2, 1.2, 0.04]
      primitive_poses:
        - position: [0.3, 0.0, -0.03]
          orientation: [0, 0, 0, 1]
