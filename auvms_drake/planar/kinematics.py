"""Closed-form kinematics and rigid-body dynamics of the planar AUVMS (no Drake here).

Generalized coordinates q = [x, y, psi, th1, th2] and velocities v = dq/dt (SI: m, rad,
m/s, rad/s). x, y locate the vehicle origin in the world (Earth-fixed) frame W; psi is the
hull's yaw; th1, th2 are the joint angles. The chain has three absolute angles

    a0 = psi,   a1 = psi + th1,   a2 = psi + th1 + th2,

and every point of interest is p = [x, y] + sum_k l_k e(a_k) with e(a) = [cos a, sin a]:

    hull centre   : l = (0, 0, 0)
    link 1 centre : l = (Lv, Lc1, 0)
    link 2 centre : l = (Lv, L1, Lc2)
    end effector  : l = (Lv, L1, L2)          (PAPER.md section 1)

Everything below follows from that one structure, which is why it is written once here and
used by the plant's added-mass block, the controllers' nominal model and the tests. The
functions take numpy arrays (or pydrake symbolic Expressions where noted) and never a
Drake context, so they can be reused and tested alone.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

# d a_k / d q for the three absolute angles (rows k = 0, 1, 2).
ANGLE_JACOBIAN = np.array(
    [
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 1.0, 0.0],
        [0.0, 0.0, 1.0, 1.0, 1.0],
    ]
)


@dataclasses.dataclass(frozen=True)
class RigidBodyParams:
    """Inertial and geometric parameters of the AUVMS (Appendix A of the paper).

    Units: kg, kg m^2, m. Inertias are about each body's centre of mass, about the
    vertical axis.
    """

    m: float = 125.0
    Iz: float = 50.0
    m1: float = 5.0
    m2: float = 2.0
    L1: float = 0.3
    L2: float = 0.2
    Lv: float = 0.4
    Lc1: float = 0.15
    Lc2: float = 0.1
    Iz1: float = 0.05
    Iz2: float = 0.03

    def lever_arms(self, body: str) -> tuple[float, float, float]:
        """(l0, l1, l2) of a named point: 'hull', 'link1', 'link2' or 'ee'."""
        return {
            "hull": (0.0, 0.0, 0.0),
            "link1": (self.Lv, self.Lc1, 0.0),
            "link2": (self.Lv, self.L1, self.Lc2),
            "ee": (self.Lv, self.L1, self.L2),
        }[body]


def absolute_angles(q):
    """Angles a0, a1, a2 (rad) for q of shape (..., 5)."""
    q = np.asarray(q)
    a0 = q[..., 2]
    a1 = a0 + q[..., 3]
    a2 = a1 + q[..., 4]
    return a0, a1, a2


def point_position(q, lever):
    """World position [x, y] of the point with lever arms `lever` for q of shape (..., 5)."""
    q = np.asarray(q)
    a = absolute_angles(q)
    px = q[..., 0] + sum(l * np.cos(ak) for l, ak in zip(lever, a))
    py = q[..., 1] + sum(l * np.sin(ak) for l, ak in zip(lever, a))
    return np.stack([px, py], axis=-1)


def forward_kinematics(q, params: RigidBodyParams = RigidBodyParams()):
    """End-effector position mu = [x_t, y_t] in W (m), eq. (7) of the paper; q is (..., 5)."""
    return point_position(q, params.lever_arms("ee"))


def point_jacobian(q, lever):
    """2 x 5 Jacobian of a point's world velocity, d p / d q, at a single q."""
    a = absolute_angles(q)
    J = np.zeros((2, 5))
    J[0, 0] = 1.0
    J[1, 1] = 1.0
    for l, ak, row in zip(lever, a, ANGLE_JACOBIAN):
        if l:
            J[0] += -l * math.sin(ak) * row
            J[1] += l * math.cos(ak) * row
    return J


def point_jacobian_dot_times_v(q, v, lever):
    """Jdot(q, v) v for a point: its centripetal acceleration, -sum_k l_k e(a_k) w_k^2."""
    a = absolute_angles(q)
    w = ANGLE_JACOBIAN @ np.asarray(v)
    out = np.zeros(2)
    for l, ak, wk in zip(lever, a, w):
        out[0] -= l * math.cos(ak) * wk * wk
        out[1] -= l * math.sin(ak) * wk * wk
    return out


def jacobian(q, params: RigidBodyParams = RigidBodyParams()):
    """Task Jacobian J(q) (2 x 5), mu' = J q', eq. (8)."""
    return point_jacobian(q, params.lever_arms("ee"))


def jacobian_dot_times_v(q, v, params: RigidBodyParams = RigidBodyParams()):
    """Jdot(q, q') q' (2,), so that mu'' = J q'' + Jdot q'."""
    return point_jacobian_dot_times_v(q, v, params.lever_arms("ee"))


def _bodies(params: RigidBodyParams):
    """(mass, yaw inertia, lever arms of the centre, angle index) of each rigid body."""
    return (
        (params.m, params.Iz, params.lever_arms("hull"), 0),
        (params.m1, params.Iz1, params.lever_arms("link1"), 1),
        (params.m2, params.Iz2, params.lever_arms("link2"), 2),
    )


def mass_matrix(q, params: RigidBodyParams = RigidBodyParams()):
    """Rigid-body mass matrix M(q) (5 x 5), sum of m J_p' J_p + I J_a' J_a over the bodies."""
    M = np.zeros((5, 5))
    for m, I, lever, k in _bodies(params):
        Jp = point_jacobian(q, lever)
        M += m * (Jp.T @ Jp)
        M += I * np.outer(ANGLE_JACOBIAN[k], ANGLE_JACOBIAN[k])
    return M


def bias_term(q, v, params: RigidBodyParams = RigidBodyParams()):
    """Coriolis and centripetal term C(q, v) v (5,), sum of m J_p' (Jdot_p v).

    The angular part contributes nothing because each absolute angle is linear in q.
    """
    c = np.zeros(5)
    for m, _, lever, _ in _bodies(params):
        if any(lever):
            c += m * (point_jacobian(q, lever).T @ point_jacobian_dot_times_v(q, v, lever))
    return c


def body_velocity_jacobian(q, body: str, params: RigidBodyParams = RigidBodyParams()):
    """3 x 5 Jacobian J_b of a body's planar body-frame velocity nu_b = [u, v, r]_B.

    nu_b = [R(a)' J_p; J_a] q', with the body's absolute angle a and the point at its centre.
    """
    lever = params.lever_arms(body)
    k = {"hull": 0, "link1": 1, "link2": 2}[body]
    ang = absolute_angles(q)[k]
    c, s = math.cos(ang), math.sin(ang)
    Jp = point_jacobian(q, lever)
    Jb = np.empty((3, 5))
    Jb[0] = c * Jp[0] + s * Jp[1]
    Jb[1] = -s * Jp[0] + c * Jp[1]
    Jb[2] = ANGLE_JACOBIAN[k]
    return Jb


def relative_generalized_velocity(v, current_W):
    """v_r: the generalized velocity relative to the water (x', y' minus the current)."""
    v_r = np.array(v, dtype=float)
    v_r[0] -= current_W[0]
    v_r[1] -= current_W[1]
    return v_r


def mass_matrix_and_bias(q, v, params: RigidBodyParams = RigidBodyParams()):
    """M(q) and C(q, v) v, expanded by hand in scalar math for the simulation's hot path.

    Same quantities as `mass_matrix` and `bias_term` (tests hold them equal); about 10x
    cheaper because it makes no small numpy temporaries.
    """
    p = params
    a0 = q[2]
    a1 = a0 + q[3]
    a2 = a1 + q[4]
    c0, s0 = math.cos(a0), math.sin(a0)
    c1, s1 = math.cos(a1), math.sin(a1)
    c2, s2 = math.cos(a2), math.sin(a2)
    w0 = v[2]
    w1 = w0 + v[3]
    w2 = w1 + v[4]
    # Columns psi, th1, th2 of the centre-point Jacobians of link 1 (P1) and link 2 (P2).
    P1 = ((-p.Lv * s0 - p.Lc1 * s1, p.Lv * c0 + p.Lc1 * c1), (-p.Lc1 * s1, p.Lc1 * c1), (0.0, 0.0))
    P2 = (
        (-p.Lv * s0 - p.L1 * s1 - p.Lc2 * s2, p.Lv * c0 + p.L1 * c1 + p.Lc2 * c2),
        (-p.L1 * s1 - p.Lc2 * s2, p.L1 * c1 + p.Lc2 * c2),
        (-p.Lc2 * s2, p.Lc2 * c2),
    )
    # Centripetal accelerations of the link centres, Jdot_p v.
    A1 = (-(p.Lv * c0 * w0 * w0 + p.Lc1 * c1 * w1 * w1), -(p.Lv * s0 * w0 * w0 + p.Lc1 * s1 * w1 * w1))
    A2 = (
        -(p.Lv * c0 * w0 * w0 + p.L1 * c1 * w1 * w1 + p.Lc2 * c2 * w2 * w2),
        -(p.Lv * s0 * w0 * w0 + p.L1 * s1 * w1 * w1 + p.Lc2 * s2 * w2 * w2),
    )
    m1, m2 = p.m1, p.m2
    M = np.empty((5, 5))
    Cv = np.empty(5)
    M[0, 0] = M[1, 1] = p.m + m1 + m2
    M[0, 1] = M[1, 0] = 0.0
    Cv[0] = m1 * A1[0] + m2 * A2[0]
    Cv[1] = m1 * A1[1] + m2 * A2[1]
    # Rotational inertia seen by the angle coordinates: body k turns with a_k.
    rot = (
        (p.Iz + p.Iz1 + p.Iz2, p.Iz1 + p.Iz2, p.Iz2),
        (p.Iz1 + p.Iz2, p.Iz1 + p.Iz2, p.Iz2),
        (p.Iz2, p.Iz2, p.Iz2),
    )
    for i in range(3):
        P1i, P2i = P1[i], P2[i]
        M[0, 2 + i] = M[2 + i, 0] = m1 * P1i[0] + m2 * P2i[0]
        M[1, 2 + i] = M[2 + i, 1] = m1 * P1i[1] + m2 * P2i[1]
        Cv[2 + i] = m1 * (P1i[0] * A1[0] + P1i[1] * A1[1]) + m2 * (P2i[0] * A2[0] + P2i[1] * A2[1])
        for j in range(i, 3):
            P1j, P2j = P1[j], P2[j]
            M[2 + i, 2 + j] = M[2 + j, 2 + i] = (
                m1 * (P1i[0] * P1j[0] + P1i[1] * P1j[1])
                + m2 * (P2i[0] * P2j[0] + P2i[1] * P2j[1])
                + rot[i][j]
            )
    return M, Cv
