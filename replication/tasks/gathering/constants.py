"""The gathering simulator's constants (Hewland's ``hons-simulator``, traced in the study README).

Shared by the production world (``world``), its sensors (``sensors``) and the reference
(``replication/references/gathering``), so no module of the world needs another's code for a
number.
"""

import numpy as np

DT = 0.1
G = 9.81
ROBOT_RADIUS, ROBOT_MASS = 0.15, 0.7
ROBOT_FRICTION, ROBOT_ELASTICITY = 0.7, 1.0
ROBOT_GROUND_COF, ROBOT_TORQUE_COF = 0.2, 0.06
WHEEL_FMAX = 2.5  # N per wheel (tau_max 0.075 N m / wheel radius 0.03 m)
WHEEL_OFFSET = 0.75 * ROBOT_RADIUS
RAMP_FLAT, RAMP_ZERO = 0.2, 0.5  # m/s
LATERAL_CAP, LATERAL_GAIN, ANGULAR_GAIN = 1.0, 0.8, 0.08
BOX_SIZE = np.array([0.4, 0.6, 0.8])
BOX_MASS = np.array([1.0, 3.0, 6.0])
BOX_VALUE = np.array([1.0, 2.0, 3.0])
BOX_NEEDS = np.array([1, 2, 3])  # robots that must push together
BOX_FRICTION, BOX_ELASTICITY = 0.3, 0.4
BOX_GROUND_COF, BOX_TORQUE_COF = 0.1, 0.01
WALL_FRICTION, WALL_ELASTICITY = 0.8, 1.0
LINEAR_DAMPING = 0.1  # Box2D: v *= 1 / (1 + dt c) per step -> pymunk's per-second factor
DAMPING = (1.0 / (1.0 + DT * LINEAR_DAMPING)) ** (1.0 / DT)
GRIP_REACH = 0.1  # grip point (r + 0.05 ahead) within this distance of a box surface
COOLDOWN = 20  # steps a robot that gave up waiting cannot grip again
STALL_SPEED = 0.02  # m/s: a gripped box slower than this "cannot be moved" (it waits)
PLACE_PAD = 0.03
#: Table 1: (resource, trash) counts of small, medium, large objects per environment
ENVIRONMENTS = {1: ((8, 2), (4, 1), (0, 0)), 2: ((4, 1), (4, 1), (4, 1)), 3: ((0, 0), (4, 1), (8, 2))}
