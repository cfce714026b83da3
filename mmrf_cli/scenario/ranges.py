"""The range of every number a scenario file holds, in one place.

Every number is checked against its range when the file is loaded, and the finding names the key
and the range; ``docs/scenario-format.md`` ("Limits") lists them all. A bound is where a run stops
meaning anything (a block pushed a kilometre, a run of a day) or where the physics, the inverse
kinematics or the arithmetic would break before the run could fail with a reason (a 1e308 kg
block, a jitter of 1e300 m): ``mmrf run`` must not start on what it would crash on.

Each range is the keyword bounds of :meth:`mmrf_cli.scenario.yaml_lines.Fields.number`: ``gt``
(>), ``ge`` (>=), ``le`` (<=).
"""

from __future__ import annotations

import math

Bounds = dict[str, float]

#: Any x or y of a point [m]: the table centre, the robot base, a block position, a region
#: centre, a ``put ... at`` point (each must also lie on the table); and any x, y or z of an
#: obstacle's position or waypoint (its footprint on the table, its bottom not below the top).
COORDINATE: Bounds = {"ge": -10.0, "le": 10.0}
#: A side of the table or of a region [m]: 10 m is a room, far beyond the arm's reach.
EXTENT: Bounds = {"gt": 0.0, "le": 10.0}
#: The edge of a block [m]: from a die to a box far wider than the gripper opens.
BLOCK_SIZE: Bounds = {"ge": 0.005, "le": 0.5}
#: The mass of a block [kg]: from a sugar cube to far more than the Panda lifts (3 kg); at
#: 1e308 kg the physics computes nan.
MASS: Bounds = {"ge": 0.001, "le": 100.0}
#: The lateral friction coefficient of a block: rubber on rubber is about 1.
FRICTION: Bounds = {"gt": 0.0, "le": 10.0}
#: A yaw or a turn [rad]: a full turn either way.
ANGLE: Bounds = {"ge": -2 * math.pi, "le": 2 * math.pi}
#: The fraction of the joint velocity and acceleration limits the arm uses; below 0.01 a
#: subtask takes hours.
SPEED: Bounds = {"ge": 0.01, "le": 1.0}
#: ``layout_jitter`` and ``sensing.position_noise``, standard deviations [m]: 5 cm is a block's
#: width, more is not a perturbation of the layout but another layout.
DEVIATION: Bounds = {"ge": 0.0, "le": 0.05}
#: A person's push, ``displace ... by`` dx and dy [m]; farther moves are ``put ... at``.
PUSH: Bounds = {"ge": -1.0, "le": 1.0}
#: ``limits.time`` and the patiences [s of simulated time]: an hour is twelve times the default.
DURATION: Bounds = {"gt": 0.0, "le": 3600.0}
#: ``at`` [s after execution started]; it must also come before ``limits.time``.
MOMENT: Bounds = {"ge": 0.0, "le": 3600.0}
#: A side or the height of an obstacle [m]: from a post to a wall as high as a person.
OBSTACLE_SIZE: Bounds = {"gt": 0.0, "le": 2.0}
#: The radius of a cylindrical obstacle [m]: a column up to 2 m across, as wide as the sides.
OBSTACLE_RADIUS: Bounds = {"gt": 0.0, "le": 1.0}
#: How fast a ``move`` or ``reach`` carries an obstacle [m/s]: a person's hand moves about
#: 1 m/s; much faster, the physics steps it through the blocks it should push.
OBSTACLE_SPEED: Bounds = {"gt": 0.0, "le": 2.0}
#: How long a ``reach`` holds the obstacle at its last waypoint [s]: up to an hour, as ``for``.
HOLD: Bounds = {"ge": 0.0, "le": 3600.0}
#: ``compute_scale``: from a computer a thousand times faster to one ten thousand times slower
#: (a planning call then costs minutes of simulated time).
COMPUTE_SCALE: Bounds = {"ge": 1e-3, "le": 1e4}

#: The seed, as ``--seed`` takes it: the range of a 32-bit unsigned integer.
SEED = (0, 2**32 - 1)
#: Most blocks: a scene needs a handful, and planning grows with every block.
MAX_BLOCKS = 64
#: Most regions: the overlap check compares every pair.
MAX_REGIONS = 64
#: Most obstacles: every one is in every collision check of the arm.
MAX_OBSTACLES = 64
#: Most waypoints of a ``move`` or ``reach``: a person's gesture needs a few.
MAX_WAYPOINTS = 50
#: Most interference events: a run checks every pending one at every step.
MAX_EVENTS = 1000
