"""Hydrodynamic drag on the hull and on the arm links, relative to the current.

Hull (Fossen's planar damping on nu_r = [u_r, v_r, r] in the body frame B, with the
paper's coupled sway-yaw terms; coefficients are the positive entries of D(nu_r)):

    X = -(Xu u_r + Xuu |u_r| u_r)
    Y = -(Yv v_r + Yvv |v_r| v_r + Yr r + Yrr |r| r)
    N = -(Nv v_r + Nvv |v_r| v_r + Nr r + Nrr |r| r)

mapped to generalized forces by J_hull' (x, y components rotated into W).

Each link (linear damping at its centre, axial a / normal n / rotational w):

    [F_a, F_n] = -[d_a u_rb, d_n v_rb] in the link frame,   tau = -d_w omega_b

with [u_rb, v_rb] the link centre's velocity relative to the water in the link frame;
generalized force J_p' F_W + J_a' tau.

The law runs inside the `Hydrodynamics` block (hydrodynamics.py), which lists the ports.
"""

from __future__ import annotations

import math
import types

import numpy as np

from auvms_drake.planar.kinematics import ANGLE_JACOBIAN, RigidBodyParams
from auvms_drake.planar.parameters import PlanarDrag

# Which absolute angles a_j each generalized coordinate turns (from ANGLE_JACOBIAN).
_ANGLES_OF = {coord: [j for j in range(3) if ANGLE_JACOBIAN[j, coord]] for coord in range(2, 5)}


def hull_damping_wrench_B(nu_r, cfg: PlanarDrag, abs_=np.abs):
    """[X, Y, N]_B (N, N, N m) from the hull's relative body velocity nu_r = [u, v, r]."""
    u, v, r = nu_r
    X = -(cfg.Xu * u + cfg.Xuu * abs_(u) * u)
    Y = -(cfg.Yv * v + cfg.Yvv * abs_(v) * v + cfg.Yr * r + cfg.Yrr * abs_(r) * r)
    N = -(cfg.Nv * v + cfg.Nvv * abs_(v) * v + cfg.Nr * r + cfg.Nrr * abs_(r) * r)
    return X, Y, N


def drag_generalized_force(q, v, current_W, cfg: PlanarDrag, params: RigidBodyParams, ops=np):
    """Generalized drag force (5,) for one state.

    `ops` supplies cos, sin and abs: numpy (floats, arrays or symbolic Expressions) by
    default, or `SCALAR_OPS` (the math module's, ~20x faster on plain floats).
    """
    a = (q[2], q[2] + q[3], q[2] + q[3] + q[4])
    w = (v[2], v[2] + v[3], v[2] + v[3] + v[4])
    cos = [ops.cos(ak) for ak in a]
    sin = [ops.sin(ak) for ak in a]
    rx, ry = v[0] - current_W[0], v[1] - current_W[1]

    # Hull: body-frame relative velocity, damping wrench, rotated back to W.
    nu_r = (cos[0] * rx + sin[0] * ry, -sin[0] * rx + cos[0] * ry, w[0])
    X, Y, N = hull_damping_wrench_B(nu_r, cfg, ops.abs)
    force = [cos[0] * X - sin[0] * Y, sin[0] * X + cos[0] * Y, N, 0.0, 0.0]

    for k, coeffs in ((1, cfg.link1), (2, cfg.link2)):
        d_axial, d_normal, d_rot = coeffs
        if not (d_axial or d_normal or d_rot):
            continue
        lever = params.lever_arms(f"link{k}")
        # d p / d a_j for each absolute angle: l_j e'(a_j)
        dp = [(-l * sin[j], l * cos[j]) for j, l in enumerate(lever)]
        px = rx + sum(dp[j][0] * w[j] for j in range(3))
        py = ry + sum(dp[j][1] * w[j] for j in range(3))
        ub = cos[k] * px + sin[k] * py
        vb = -sin[k] * px + cos[k] * py
        Fx = -(cos[k] * d_axial * ub - sin[k] * d_normal * vb)
        Fy = -(sin[k] * d_axial * ub + cos[k] * d_normal * vb)
        tau = -d_rot * w[k]
        force[0] = force[0] + Fx
        force[1] = force[1] + Fy
        for coord in range(2, 5):
            # generalized coordinate `coord` moves angle j when ANGLE_JACOBIAN[j, coord] = 1
            gx = sum(dp[j][0] for j in _ANGLES_OF[coord])
            gy = sum(dp[j][1] for j in _ANGLES_OF[coord])
            force[coord] = force[coord] + Fx * gx + Fy * gy + (tau if k in _ANGLES_OF[coord] else 0.0)
    return force


SCALAR_OPS = types.SimpleNamespace(cos=math.cos, sin=math.sin, abs=abs)
