"""Noise on a measured attitude quaternion, as a small rotation (no Drake).

A quaternion q = [w, x, y, z] (Drake's order, q_WB: B's orientation in W) cannot take
additive noise: q + n leaves the unit sphere and its error depends on q. The measured
attitude is instead the true (lagged, renormalised) one turned by a small random rotation
about the *body* axes:

    q_meas = normalize(q) (x) exp(dtheta),   exp(dtheta) = [cos(|dtheta|/2), sin(|dtheta|/2) dtheta/|dtheta|]
    R_WB,meas = R_WB R(dtheta),              dtheta ~ N(0, sigma^2 I) (rad)

so the attitude error R_WB' R_WB,meas is a rotation by dtheta in B: each component of the
error's rotation vector has standard deviation sigma whatever the attitude (a gyro/AHRS error
model in the body frame). `rotation_vector_error(q_true, q_meas)` recovers dtheta, which is
how the tests check the statistics. The sign of q is kept (q and -q are the same attitude;
no hemisphere flip is introduced).
"""

from __future__ import annotations

import math


def quaternion_multiply(a, b):
    """Hamilton product a (x) b of [w, x, y, z] quaternions (R(a b) = R(a) R(b))."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quaternion_exp(dtheta):
    """The unit quaternion of a rotation by |dtheta| about dtheta/|dtheta|."""
    x, y, z = dtheta
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-12:
        return (1.0, 0.5 * x, 0.5 * y, 0.5 * z)  # first order; exact to rounding here
    s = math.sin(0.5 * angle) / angle
    return (math.cos(0.5 * angle), s * x, s * y, s * z)


def normalize(q):
    """q / |q|; a zero quaternion (an uninitialised lag) is an error, not the identity."""
    n = math.sqrt(sum(c * c for c in q))
    if not n > 1e-12:
        raise ValueError(f"cannot normalise the quaternion {list(q)}: initialise the sensor lag state")
    return tuple(c / n for c in q)


def perturb(q, dtheta):
    """normalize(q) (x) exp(dtheta): q turned by dtheta about its own (body) axes."""
    return quaternion_multiply(normalize(q), quaternion_exp(dtheta))


def rotation_vector_error(q_true, q_meas):
    """dtheta with q_meas = q_true (x) exp(dtheta) (the shortest one, |dtheta| <= pi)."""
    w, x, y, z = quaternion_multiply((q_true[0], -q_true[1], -q_true[2], -q_true[3]), q_meas)
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-15:
        return (2.0 * x, 2.0 * y, 2.0 * z)
    angle = 2.0 * math.atan2(s, w)
    return (angle * x / s, angle * y / s, angle * z / s)
