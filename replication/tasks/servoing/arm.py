"""The servoing task's robot: a 7-axis KUKA iiwa in pybullet with the camera at its flange.

pybullet (DIRECT mode) loads ``kuka_iiwa/model.urdf`` from ``pybullet_data``; the camera frame
is the frame of the last link (``lbr_iiwa_link_7``), its optical axis the link's z axis, looking
down at a target on the floor 0.55 m in front of the base. A task pose ``(tx, ty, Z)`` (mm, see
:mod:`replication.tasks.servoing.data`) is the camera at ``T + (-tx, ty, Z)`` with the rotation
``diag(-1, 1, -1)`` (Euler (0, pi, 0)). Poses are reached by plain iterated
``calculateInverseKinematics`` (the null-space variant stalls at about 2 mm); a pose the solver
cannot reach within 0.1 mm / 1 mrad raises ``ValueError`` naming it. The arm is used to check
the numpy evaluation (a move executed on the arm gives the same image), not in the hot path.
"""

from __future__ import annotations

import numpy as np

from replication.tasks.servoing.data import FOCAL_MM, markers

TARGET_M = np.array([0.55, 0.0, 0.0])  # target centre in the world (base at the origin)
CAMERA_R = np.diag([-1.0, 1.0, -1.0])  # camera axes in the world, for every task pose
EE_LINK = 6
HOME_Q = np.array([0.0, 0.6, 0.0, -1.4, 0.0, 1.1, 0.0])
POS_TOL_M = 1e-4
ROT_TOL = 1e-3


class Arm:
    """A pybullet DIRECT client holding one KUKA iiwa; close it with :meth:`close`."""

    def __init__(self) -> None:
        import pybullet as p
        import pybullet_data

        self.p = p
        self.client = p.connect(p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        self.robot = p.loadURDF("kuka_iiwa/model.urdf", useFixedBase=True,
                                physicsClientId=self.client)
        self.orn = p.getQuaternionFromEuler([0.0, np.pi, 0.0])

    def close(self) -> None:
        self.p.disconnect(physicsClientId=self.client)

    def set_q(self, q: np.ndarray) -> None:
        for j in range(7):
            self.p.resetJointState(self.robot, j, float(q[j]), physicsClientId=self.client)

    def camera(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and rotation matrix of the flange camera at joints ``q``."""
        self.set_q(q)
        st = self.p.getLinkState(self.robot, EE_LINK, computeForwardKinematics=True,
                                 physicsClientId=self.client)
        rot = np.array(self.p.getMatrixFromQuaternion(st[5])).reshape(3, 3)
        return np.array(st[4]), rot

    def reach(self, position: np.ndarray, q0: np.ndarray = HOME_Q, label: str = "pose") -> np.ndarray:
        """Joint angles putting the camera at ``position`` (m) looking down; ``ValueError`` if not."""
        q = np.array(q0, dtype=float)
        for _ in range(50):
            self.set_q(q)
            q = np.array(self.p.calculateInverseKinematics(
                self.robot, EE_LINK, list(position), self.orn, maxNumIterations=200,
                residualThreshold=1e-8, physicsClientId=self.client))
            pos, rot = self.camera(q)
            rot_err = np.linalg.norm(rot - CAMERA_R)
            if np.linalg.norm(pos - position) < POS_TOL_M and rot_err < ROT_TOL:
                return q
        raise ValueError(f"unreachable {label}: camera at {np.round(position, 4).tolist()} m "
                         f"(IK error {np.linalg.norm(pos - position) * 1e3:.2f} mm, {rot_err:.2e} rad)")

    def solve(self, pose: np.ndarray) -> np.ndarray:
        """Joint angles of task pose ``(tx, ty, Z)`` (mm)."""
        return self.reach(pose_to_world(pose), label=f"pose {np.round(pose, 2).tolist()} mm")

    def image(self, q: np.ndarray) -> np.ndarray:
        """Image features (8,) in sensor mm seen by the flange camera at joints ``q``."""
        pos, rot = self.camera(q)
        return project_world(pos, rot)

    def execute(self, q: np.ndarray, move_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Execute a camera-frame move from joints ``q``: new joints and the image there."""
        pos, rot = self.camera(q)
        target = pos + rot @ (np.asarray(move_mm, float) / 1000.0)
        q_new = self.reach(target, q0=q, label="move target")
        return q_new, self.image(q_new)


def pose_to_world(pose: np.ndarray) -> np.ndarray:
    """World camera position (m) of task pose ``(tx, ty, Z)`` (mm)."""
    tx, ty, z = np.asarray(pose, float)
    return TARGET_M + np.array([-tx, ty, z]) / 1000.0


def marker_world() -> np.ndarray:
    """(4, 3) world marker positions (m): the target's square in the camera-aligned frame."""
    m = markers() / 1000.0
    return TARGET_M + np.column_stack([-m[:, 0], m[:, 1], np.zeros(4)])


def project_world(cam_pos: np.ndarray, cam_rot: np.ndarray, focal: float = FOCAL_MM) -> np.ndarray:
    """General pinhole projection (any camera rotation) of the markers, sensor mm (8,)."""
    pc = (marker_world() - cam_pos) @ cam_rot  # rows: R^T (P - c)
    return np.column_stack([focal * pc[:, 0] / pc[:, 2], focal * pc[:, 1] / pc[:, 2]]).reshape(8)
