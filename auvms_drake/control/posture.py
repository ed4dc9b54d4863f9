"""The null-space posture of any AUVMS: which coordinates are held, and their PID (NumPy only
at run time; the plant's joint structure is read once, at construction).

Held coordinates ("posture"), in the order of the plant's velocities:
- a floating body's attitude (three coordinates): roll and pitch level, heading at its value in
  q_nominal. The desired frame D is R_WD = Rz(yaw_0) (yaw_0 of q_nominal's R_WB); the error is
  the rotation vector of R_DB = R_WD' R_WB, in D's components (rotation_vector below), and its
  rate is taken as the body's angular velocity in D, w_D = R_WD' w_WB (equal to first order in
  the error). Gains [roll, pitch, yaw] act about D's axes (D's z is the world's vertical).
- every revolute (or continuous) joint at its value in q_nominal, the error wrapped to
  (-pi, pi]: the arm's joints, and the planar model's heading psi.
Free coordinates: a floating body's translation and every prismatic joint (the planar model's
x, y). The task-space model (general_task.py) chooses their part of a_0 so that J a_0 = 0
when it can (a point task), as the planar controller does.

    a_0[held] = -Kp e - Kd e' - Ki integral(e),   e' := w_D for the attitude, the joint rate otherwise
    integral(e)[k+1] = clip(integral(e)[k] + h e[k], -limit, limit)   (control.pid.clipped_integral_step)

For the attitude a_0 is the angular acceleration R_WD a_D in W (Drake's floating-joint
velocities are [w_WB; v_WBo] in W).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.multibody.tree import JointIndex

from auvms_drake.control.pid import clipped_integral_step


def wrap_angle(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def quaternion_to_rotation(wxyz):
    """R (3 x 3) of a quaternion [w, x, y, z] (normalized here: measured ones are noisy)."""
    w, x, y, z = wxyz
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotation_vector(R):
    """phi (3) with R = exp(S(phi)), |phi| <= pi: the axis-angle of a rotation matrix.

    The angle from atan2(sin, cos) (acos alone loses half the digits near 0 and pi); near pi
    the axis from the symmetric part, sym(R) = cos(a) I + (1 - cos(a)) n n'."""
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    s = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])  # 2 sin(angle) axis
    sin = 0.5 * math.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    angle = math.atan2(sin, c)
    if angle < 1e-6:
        return 0.5 * s  # sin(angle) ~ angle
    if math.pi - angle > 1e-3:
        return (angle / (2.0 * sin)) * s
    A = (0.5 * (R + R.T) - c * np.eye(3)) / (1.0 - c)  # n n'
    k = int(np.argmax(np.diag(A)))
    axis = A[:, k] / math.sqrt(A[k, k])
    if axis @ s < 0:
        axis = -axis
    return angle * axis


def _level_attitude_error(wxyz, c, s):
    """phi(R_WD' R_WB) with R_WD = Rz(yaw_0) (c, s its cos, sin), in plain float math: the
    same as rotation_vector(R_WD.T @ quaternion_to_rotation(wxyz)) at a fifth of the cost
    (numpy's per-call overhead on 3 x 3 arrays dominates)."""
    w, x, y, z = wxyz
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    # the quaternion of R_DB: q_DW * q_WB with q_DW = (cos(yaw/2), 0, 0, -sin(yaw/2))
    ch, sh = math.sqrt(max(0.0, 0.5 * (1.0 + c))), math.copysign(math.sqrt(max(0.0, 0.5 * (1.0 - c))), s)
    qw, qx, qy, qz = ch * w + sh * z, ch * x + sh * y, ch * y - sh * x, ch * z - sh * w
    if qw < 0.0:  # the shorter way round: angle in [0, pi]
        qw, qx, qy, qz = -qw, -qx, -qy, -qz
    sin_half = math.sqrt(qx * qx + qy * qy + qz * qz)
    if sin_half < 1e-12:
        return 2.0 * qx, 2.0 * qy, 2.0 * qz
    k = 2.0 * math.atan2(sin_half, qw) / sin_half
    return k * qx, k * qy, k * qz


class Posture:
    """Held coordinates and their PID; see the module docstring.

    plant: a finalized MultibodyPlant (only its structure is read); q_nominal (nq): the
    posture to hold (usually the initial q); kp, kd, ki: one gain per held coordinate
    (1/s^2, 1/s, 1/s^3; ki None: zero); integral_limit: bound of each integrated error (rad s).
    """

    def __init__(self, plant, q_nominal, kp, kd, ki=None, integral_limit=1.0):
        q_nominal = np.asarray(q_nominal, dtype=float)
        if q_nominal.shape != (plant.num_positions(),):
            raise ValueError(f"q_nominal must have the plant's {plant.num_positions()} positions, got {q_nominal.size}")
        self.nv = plant.num_velocities()
        self.attitudes = []  # (q start of the quaternion, v start of w_WB, R_WD, cos yaw_0, sin yaw_0)
        self.joints = []  # (q index, v index, q nominal)
        held, free, names = [], [], []
        floating = {int(plant.get_body(i).index()) for i in plant.GetFloatingBaseBodies()}
        for j in range(plant.num_joints()):
            joint = plant.get_joint(JointIndex(j))
            nv, kind = joint.num_velocities(), joint.type_name()
            if nv == 0:
                continue
            qs, vs = joint.position_start(), joint.velocity_start()
            if kind == "quaternion_floating" and int(joint.child_body().index()) in floating:
                R_WB = quaternion_to_rotation(q_nominal[qs:qs + 4])
                yaw = math.atan2(R_WB[1, 0], R_WB[0, 0])
                c, s = math.cos(yaw), math.sin(yaw)
                R_WD = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
                self.attitudes.append((qs, vs, R_WD, c, s))
                held.extend(range(vs, vs + 3))
                free.extend(range(vs + 3, vs + 6))
                names.extend(f"{joint.child_body().name()}_{a}" for a in ("roll", "pitch", "yaw"))
            elif kind == "revolute":
                self.joints.append((qs, vs, float(q_nominal[qs])))
                held.append(vs)
                names.append(joint.name())
            elif kind == "prismatic":
                free.append(vs)
            else:
                raise ValueError(f"posture: joint '{joint.name()}' of type {kind} is not supported (revolute, prismatic, or a floating body)")
        # Held coordinates in v order (attitude blocks are contiguous in v).
        order = np.argsort(held, kind="stable")
        self.held = np.array(held, dtype=int)[order]
        self.names = [names[i] for i in order]
        self.free = np.array(sorted(free), dtype=int)
        k = self.size = len(self.held)
        gains = []
        for key, g in (("kp", kp), ("kd", kd), ("ki", ki if ki is not None else [0.0] * k)):
            g = [float(x) for x in g]
            if len(g) != k:
                raise ValueError(f"posture {key} needs {k} gains ({', '.join(self.names)}), got {len(g)}")
            gains.append(np.array(g))
        self.kp, self.kd, self.ki = gains
        self.integral_limit = float(integral_limit)
        # Where each group's errors sit in the held vector.
        slot = {int(v): i for i, v in enumerate(self.held)}
        self._att_slots = [slot[vs] for _, vs, *_ in self.attitudes]
        self._joint_slots = np.array([slot[vs] for _, vs, _ in self.joints], dtype=int)
        self._joint_q = np.array([qs for qs, _, _ in self.joints], dtype=int)
        self._joint_v = np.array([vs for _, vs, _ in self.joints], dtype=int)
        self._joint_nominal = np.array([qn for _, _, qn in self.joints])
        # The same as plain lists for the per-sample float path.
        self._joint_list = [(qs, vs, qn, slot[vs]) for qs, vs, qn in self.joints]
        self._held_list = self.held.tolist()
        self._gains = (self.kp.tolist(), self.kd.tolist(), self.ki.tolist())

    def error_lists(self, q, v):
        """(e, e') (k floats each) at q, v (float sequences): plain float math, as
        _level_attitude_error (the per-sample path: NumPy's per-call overhead dominates
        on vectors this short)."""
        e, de = [0.0] * self.size, [0.0] * self.size
        for (qs, vs, _, c, s), i in zip(self.attitudes, self._att_slots):
            e[i:i + 3] = _level_attitude_error(q[qs:qs + 4], c, s)
            wx, wy, wz = v[vs], v[vs + 1], v[vs + 2]
            de[i:i + 3] = (c * wx + s * wy, -s * wx + c * wy, wz)  # R_WD' w_WB
        pi, two_pi = math.pi, 2 * math.pi
        for qs, vs, qn, i in self._joint_list:
            e[i] = (q[qs] - qn + pi) % two_pi - pi
            de[i] = v[vs]
        return e, de

    def errors_and_rates(self, q, v):
        """(e, e') (k each, arrays) at q, v; see the module docstring."""
        e, de = self.error_lists(np.asarray(q, dtype=float).tolist(), np.asarray(v, dtype=float).tolist())
        return np.array(e), np.array(de)

    def errors(self, q):
        """e (k): the posture error at q."""
        return self.errors_and_rates(q, np.zeros(self.nv))[0]

    def integral_step(self, integral, q, h):
        """The posture integral after one control period h (list of k floats)."""
        return self.integral_step_from_errors(integral, self.errors(q).tolist(), h)

    def integral_step_from_errors(self, integral, e, h):
        """integral_step for the errors e (k floats) at q, computed already."""
        return clipped_integral_step(list(integral), h, e, self.integral_limit)

    def acceleration_lists(self, e, de, integral):
        """a_0 (nv floats) from the errors and rates (error_lists) and the integral (k floats):
        the PID on the held coordinates, zero on the free ones."""
        kp, kd, ki = self._gains
        a = [0.0] * self.nv
        for j, (p, d, i) in enumerate(zip(kp, kd, ki)):
            a[self._held_list[j]] = -(p * e[j] + d * de[j] + i * integral[j])
        for (_, vs, _, c, s), i in zip(self.attitudes, self._att_slots):
            ax, ay, az = a[vs], a[vs + 1], a[vs + 2]  # the held attitude block, in D
            a[vs:vs + 3] = (c * ax - s * ay, s * ax + c * ay, az)  # R_WD a_D: D -> W
        return a

    def acceleration(self, q, v, integral, out=None):
        """a_0 (nv): the PID on the held coordinates, zero on the free ones."""
        e, de = self.error_lists(np.asarray(q, dtype=float).tolist(), np.asarray(v, dtype=float).tolist())
        a = self.acceleration_lists(e, de, np.asarray(integral, dtype=float).tolist())
        if out is None:
            return np.array(a)
        out[:] = a
        return out
