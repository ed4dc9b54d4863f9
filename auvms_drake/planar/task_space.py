"""The controller's own nominal model in task space, and redundancy resolution (no Drake).

Nominal model (hats): the plant's equations with every dynamic parameter scaled by the
scenario's uncertainty factor (0.8 in the paper: "the controller's model holds 80 % of the
true values"), per-parameter factors allowed; lengths are known exactly. It does not know
the current or the disturbance, so it evaluates hydrodynamics on v itself:

    M^(q) v' + h^(q, v) = tau,    M^ = M_RB^ + J_h' M_A^ J_h,
    h^ = C^ v + J_h'(M_A^ Jdot_h v + C_A^(nu) nu) - tau_drag^(v) - tau_friction^(v)

Task space, mu = f(q), mu' = J v (operational-space form, Khatib 1987):

    Lambda = (J M^-1 J')^-1                      M^_mu in the paper's eq. (11)
    eta    = Lambda (J M^-1 h^ - Jdot v)         C^_mu mu' + D^_mu mu' + G^_mu + F^_mu
    so that  Lambda mu'' + eta = F  for tau = J' F + N' tau_0.

Redundancy resolution (the paper is silent; docs/control.md): the dynamically consistent
inverse Jbar = M^-1 J' Lambda gives the null-space projector N' = I - J' Jbar', which
removes any effect of tau_0 on mu''. tau_0 = M^ a_0 + h^ with a_0 = -Kp e - Kd e' - Ki
integral(e) on e = (psi, th1, th2) - nominal and the vehicle part of a_0 chosen so that
J a_0 = 0: the heading and the arm's posture return to nominal while the vehicle carries
the end effector, and the integral rejects constant null-space loads (current drag and
disturbance on the hull).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auvms_drake.planar.hydrodynamics import HullAddedMassFastPath, assemble_mass_matrix, schur_factor, schur_solve
from auvms_drake.physics.joint_friction import friction_torque
from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.planar.parameters import PlanarAddedMass, PlanarDrag, PlanarFriction

INERTIAL = ("m", "Iz", "m1", "m2", "Iz1", "Iz2")
DRAG = ("Xu", "Xuu", "Yv", "Yvv", "Yr", "Yrr", "Nv", "Nvv", "Nr", "Nrr", "link1", "link2")
ADDED = ("Xudot", "Yvdot", "Nrdot")
FRICTION = ("coulomb", "viscous")
UNCERTAIN_PARAMETERS = INERTIAL + DRAG + ADDED + FRICTION


@dataclasses.dataclass
class NominalModel:
    """The controller's model: scaled copies of the plant's parameters."""

    params: RigidBodyParams
    hull_added: tuple
    drag: PlanarDrag | None
    friction: PlanarFriction | None

    @classmethod
    def from_plant(cls, params, drag_cfg, added_cfg: PlanarAddedMass, friction_cfg, factor=1.0, factors=None):
        """Scales every dynamic parameter by `factor`, or by factors[name] where given."""
        factors = dict(factors or {})
        unknown = set(factors) - set(UNCERTAIN_PARAMETERS)
        if unknown:
            raise ValueError(f"unknown uncertain parameter(s) {sorted(unknown)}; use {', '.join(UNCERTAIN_PARAMETERS)}")

        def f(name):
            return factors.get(name, factor)

        p = dataclasses.replace(params, **{n: getattr(params, n) * f(n) for n in INERTIAL})
        hull = tuple(a * f(n) for a, n in zip(added_cfg.hull, ADDED)) if added_cfg.enabled else (0.0, 0.0, 0.0)
        drag = None
        if drag_cfg.enabled:
            values = {n: getattr(drag_cfg, n) * f(n) for n in DRAG[:10]}
            values["link1"] = [c * f("link1") for c in drag_cfg.link1]
            values["link2"] = [c * f("link2") for c in drag_cfg.link2]
            drag = dataclasses.replace(drag_cfg, **values)
        friction = None
        if friction_cfg.enabled:
            friction = dataclasses.replace(
                friction_cfg,
                coulomb=[c * f("coulomb") for c in friction_cfg.coulomb],
                viscous=[c * f("viscous") for c in friction_cfg.viscous],
            )
        return cls(p, hull, drag, friction)

    def __post_init__(self):
        # The plant's hand-expanded hydrodynamics with the nominal values, in still water.
        self._fast = HullAddedMassFastPath(self.drag, self.hull_added, self.params)

    def blocks_and_bias(self, q, v):
        """((A00, A01, A11, B0, B1, D), h^) at measured q, v: the blocks of M^ as
        hydrodynamics.schur_factor takes them, and h^ (list of 5) with friction."""
        A00, A01, A11, B0, B1, D, f, Cv, b = self._fast.terms(list(q) + list(v), (0.0, 0.0))
        h = [Cv[0] + b[0] - f[0], Cv[1] + b[1] - f[1], Cv[2] + b[2] - f[2], Cv[3] - f[3], Cv[4] - f[4]]
        if self.friction is not None:
            fr = self.friction
            for i in range(2):
                h[3 + i] -= friction_torque(v[3 + i], fr.coulomb[i], fr.viscous[i], fr.smoothing_velocity, math.tanh)
        return (A00, A01, A11, B0, B1, D), h

    def dynamics(self, q, v):
        """(M^ (5 x 5), h^ (5,)) at measured q, v: M^ v' + h^ = tau."""
        blocks, h = self.blocks_and_bias(q, v)
        return assemble_mass_matrix(*blocks), np.array(h)


@dataclasses.dataclass(frozen=True)
class TaskTerms:
    """Everything the task-space controllers need at one sample, as plain float tuples
    (the block's output ports take them as they are; numpy arrays cost time per sample)."""

    mu: tuple  # end-effector position (2,), m, W
    mu_dot: tuple  # its velocity (2,), m/s
    Lambda_flat: tuple  # task inertia (2 x 2, row-major), kg
    eta: tuple  # task bias force (2,), N
    J_flat: tuple  # task Jacobian (2 x 5, row-major)
    tau_null: tuple  # null-space generalized force (5,)

    @property
    def Lambda(self) -> np.ndarray:
        return np.reshape(self.Lambda_flat, (2, 2))

    @property
    def J(self) -> np.ndarray:
        return np.reshape(self.J_flat, (2, 5))


def wrap_angle(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _end_effector_rows(q, v, p: RigidBodyParams):
    """(mu, J row 0, J row 1, Jdot v) of the end effector as plain floats."""
    a0 = q[2]
    a1 = a0 + q[3]
    a2 = a1 + q[4]
    c0, s0, c1, s1, c2, s2 = math.cos(a0), math.sin(a0), math.cos(a1), math.sin(a1), math.cos(a2), math.sin(a2)
    w0 = v[2]
    w1 = w0 + v[3]
    w2 = w1 + v[4]
    Lv, L1, L2 = p.Lv, p.L1, p.L2
    j4x, j4y = -L2 * s2, L2 * c2
    j3x, j3y = j4x - L1 * s1, j4y + L1 * c1
    j2x, j2y = j3x - Lv * s0, j3y + Lv * c0
    mu = (q[0] + Lv * c0 + L1 * c1 + L2 * c2, q[1] + Lv * s0 + L1 * s1 + L2 * s2)
    k0, k1, k2 = Lv * w0 * w0, L1 * w1 * w1, L2 * w2 * w2
    jdv = (-(k0 * c0 + k1 * c1 + k2 * c2), -(k0 * s0 + k1 * s1 + k2 * s2))
    return mu, [1.0, 0.0, j2x, j3x, j4x], [0.0, 1.0, j2y, j3y, j4y], jdv


def task_terms(model: NominalModel, q, v, q_nominal, kp, kd, posture_integral=(0.0, 0.0, 0.0), ki=(0.0, 0.0, 0.0)) -> TaskTerms:
    """Task-space model and the projected posture force at (q, v).

    Solves with the factored M^ (hydrodynamics.schur_factor): X = M^-1 J' gives
    Lambda = (J X)^-1, x_h = M^-1 h^ gives eta = Lambda (J x_h - Jdot v). The posture force
    is inverse dynamics in the null space, tau_0 = M^ a_0 + h^, with a_0 = -Kp e - Kd e' -
    Ki integral(e) on [psi, th1, th2] and its vehicle part chosen so that J a_0 = 0; h^
    carries the vehicle's own drag, which the posture loop must supply for the vehicle to
    follow the arm. Then Jbar' tau_0 = Lambda J M^-1 tau_0 = Lambda J x_h (as J a_0 = 0).
    Scalar float arithmetic: this runs at every control sample.
    """
    q = q if isinstance(q, list) else [float(x) for x in q]  # plain floats: see kinematics.py
    v = v if isinstance(v, list) else [float(x) for x in v]
    blocks, h = model.blocks_and_bias(q, v)
    A00, A01, A11, B0, B1, D = blocks
    factors = schur_factor(*blocks)
    mu, j0, j1, jdv = _end_effector_rows(q, v, model.params)

    X0, X1, xh = schur_solve(factors, *j0), schur_solve(factors, *j1), schur_solve(factors, *h)
    # J's x, y columns are the identity: j0 = [1, 0, j02, j03, j04], j1 = [0, 1, j12, j13, j14].
    _, _, j02, j03, j04 = j0
    _, _, j12, j13, j14 = j1
    # Lambda = (J M^-1 J')^-1, a symmetric 2 x 2
    p = X0[0] + j02 * X0[2] + j03 * X0[3] + j04 * X0[4]
    r = X1[0] + j02 * X1[2] + j03 * X1[3] + j04 * X1[4]
    s = X1[1] + j12 * X1[2] + j13 * X1[3] + j14 * X1[4]
    det = p * s - r * r
    L00, L01, L11 = s / det, -r / det, p / det
    w0 = xh[0] + j02 * xh[2] + j03 * xh[3] + j04 * xh[4]
    w1 = xh[1] + j12 * xh[2] + j13 * xh[3] + j14 * xh[4]
    t0, t1 = w0 - jdv[0], w1 - jdv[1]
    eta = (L00 * t0 + L01 * t1, L01 * t0 + L11 * t1)
    # a_0 on [psi, th1, th2]: PID on the posture error
    a2 = -kp[0] * wrap_angle(q[2] - q_nominal[0]) - kd[0] * v[2] - ki[0] * posture_integral[0]
    a3 = -kp[1] * wrap_angle(q[3] - q_nominal[1]) - kd[1] * v[3] - ki[1] * posture_integral[1]
    a4 = -kp[2] * wrap_angle(q[4] - q_nominal[2]) - kd[2] * v[4] - ki[2] * posture_integral[2]
    # The vehicle moves so that the posture change leaves the end effector in place
    # (J a_0 = 0): a_0 is then a null-space acceleration, and N' (M^ a_0 + h^) produces
    # exactly a_0 in the nominal model.
    a0 = -(j02 * a2 + j03 * a3 + j04 * a4)
    a1 = -(j12 * a2 + j13 * a3 + j14 * a4)
    D00, D01, D02, D11, D12, D22 = D
    b00, b01, b02 = B0
    b10, b11, b12 = B1
    F0, F1 = L00 * w0 + L01 * w1, L01 * w0 + L11 * w1
    # tau_0 = M^ a_0 + h^ - J' (Lambda J x_h)
    tau_null = (
        A00 * a0 + A01 * a1 + b00 * a2 + b01 * a3 + b02 * a4 + h[0] - F0,
        A01 * a0 + A11 * a1 + b10 * a2 + b11 * a3 + b12 * a4 + h[1] - F1,
        b00 * a0 + b10 * a1 + D00 * a2 + D01 * a3 + D02 * a4 + h[2] - (j02 * F0 + j12 * F1),
        b01 * a0 + b11 * a1 + D01 * a2 + D11 * a3 + D12 * a4 + h[3] - (j03 * F0 + j13 * F1),
        b02 * a0 + b12 * a1 + D02 * a2 + D12 * a3 + D22 * a4 + h[4] - (j04 * F0 + j14 * F1),
    )
    mu_dot = (
        v[0] + j02 * v[2] + j03 * v[3] + j04 * v[4],
        v[1] + j12 * v[2] + j13 * v[3] + j14 * v[4],
    )
    return TaskTerms(mu, mu_dot, (L00, L01, L01, L11), eta, (*j0, *j1), tau_null)


def body_wrench_and_joint_torques(tau, psi):
    """Split a generalized force into the hull's body wrench [X, Y, N]_B and joint torques."""
    c, s = math.cos(psi), math.sin(psi)
    wrench = np.array([c * tau[0] + s * tau[1], -s * tau[0] + c * tau[1], tau[2]])
    return wrench, np.array([tau[3], tau[4]])
