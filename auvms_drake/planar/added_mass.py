"""Added mass, exact: a "compensated effort" that makes the plant integrate Fossen's equations.

Drake's MultibodyPlant has no added mass. For each body b with a diagonal added-mass
matrix M_A,b (body frame, [surge, sway, yaw]) the water adds to the equations of motion

    M_A,b nu_r,b' + C_A,b(nu_r,b) nu_r,b,      nu_r,b = J_b(q) v_r

where v_r is the generalized velocity relative to the water (x', y' minus the current) and
J_b maps it to the body's planar body-frame velocity at its centre. For a constant,
uniform current nu_r,b' = J_b v' + Jdot_b v_r. With K = sum_b J_b' M_A,b J_b and
b = sum_b J_b' (M_A,b Jdot_b v_r + C_A,b nu_r,b nu_r,b), the true motion solves

    (M(q) + K(q)) v' = tau_other - C(q, v) v - b                                  (*)

The block reads tau_other (every other generalized force the plant receives), solves (*)
for v' and outputs tau_A = -K v' - b. The plant, given tau_other + tau_A, then computes
M v' = tau_other + tau_A - C v, whose solution is exactly that of (*): no previous-step
acceleration, no filtering, stable for any added-mass ratio. C_A is Fossen's for a
diagonal M_A = diag(a11, a22, a66):

    C_A(nu) nu = [-a22 v r,  a11 u r,  (a22 - a11) u v]     (last entry: Munk moment)

`added_mass_force` is the law; it runs inside the `Hydrodynamics` block
(hydrodynamics.py), which lists the ports.
"""

from __future__ import annotations

import math

import numpy as np

from auvms_drake.planar.kinematics import (
    RigidBodyParams,
    body_velocity_jacobian,
    mass_matrix_and_bias,
    point_jacobian,
    point_jacobian_dot_times_v,
)


def coriolis_added_mass(nu, a):
    """C_A(nu) nu for diagonal added mass a = (a11, a22, a66): left-hand-side convention."""
    u, v, r = nu
    return np.array([-a[1] * v * r, a[0] * u * r, (a[1] - a[0]) * u * v])


def _body_terms(q, v, v_r, body, a, params):
    """(J_b, M_A J_b, b_b) for one body with diagonal added mass a, by its Jacobians."""
    k = {"hull": 0, "link1": 1, "link2": 2}[body]
    ang = q[2] + (q[3] if k >= 1 else 0.0) + (q[4] if k >= 2 else 0.0)
    rate = v[2] + (v[3] if k >= 1 else 0.0) + (v[4] if k >= 2 else 0.0)
    c, s = math.cos(ang), math.sin(ang)
    Jb = body_velocity_jacobian(q, body, params)
    nu_r = Jb @ v_r
    # Point velocity relative to water in W, and its centripetal acceleration.
    lever = params.lever_arms(body)
    pw = point_jacobian(q, lever) @ v_r
    acc = point_jacobian_dot_times_v(q, v, lever)
    # d/dt (R' p_r) = R' p_r' + dR'/dt p_r
    jdot_vr = np.array(
        [
            c * acc[0] + s * acc[1] + rate * (-s * pw[0] + c * pw[1]),
            -s * acc[0] + c * acc[1] + rate * (-c * pw[0] - s * pw[1]),
            0.0,
        ]
    )
    A = np.asarray(a)
    return Jb, A[:, None] * Jb, Jb.T @ (A * jdot_vr + coriolis_added_mass(nu_r, a))


def added_mass_force(q, v, current_W, tau_other, bodies, params: RigidBodyParams):
    """tau_A and the resulting true acceleration v' for one state (see module docstring).

    bodies: dict body name ('hull', 'link1', 'link2') -> diagonal added mass (a11, a22,
    a66). Written with the general body Jacobians: the reference the fast path in
    hydrodynamics.py is tested against, and the path used when links carry added mass.
    """
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    M, Cv = mass_matrix_and_bias(q, v, params)
    v_r = np.array([v[0] - current_W[0], v[1] - current_W[1], v[2], v[3], v[4]])
    K = np.zeros((5, 5))
    b = np.zeros(5)
    for body, a in bodies.items():
        Jb, MJ, bb = _body_terms(q, v, v_r, body, a, params)
        K += Jb.T @ MJ
        b += bb
    vdot = np.linalg.solve(M + K, np.asarray(tau_other, dtype=float) - Cv - b)
    return -(K @ vdot) - b, vdot
