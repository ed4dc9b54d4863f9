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

from auvms_drake.drag import SCALAR_OPS, drag_generalized_force
from auvms_drake.joint_friction import friction_torque
from auvms_drake.kinematics import RigidBodyParams, mass_matrix_and_bias
from auvms_drake.scenario import AddedMassConfig, HydrodynamicDragConfig, JointFrictionConfig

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
    drag: HydrodynamicDragConfig | None
    friction: JointFrictionConfig | None

    @classmethod
    def from_plant(cls, params, drag_cfg, added_cfg: AddedMassConfig, friction_cfg, factor=1.0, factors=None):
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
        from auvms_drake.hydrodynamics import HullAddedMassFastPath

        # The plant's hand-expanded hydrodynamics with the nominal values, in still water.
        self._fast = HullAddedMassFastPath(self.drag, self.hull_added, self.params)

    def dynamics(self, q, v):
        """(M^ (5 x 5), h^ (5,)) at measured q, v: M^ v' + h^ = tau."""
        from auvms_drake.hydrodynamics import mass_matrix_and_velocity_terms

        M, h = mass_matrix_and_velocity_terms(self._fast, list(q) + list(v))
        if self.friction is not None:
            fr = self.friction
            for i in range(2):
                h[3 + i] -= friction_torque(v[3 + i], fr.coulomb[i], fr.viscous[i], fr.smoothing_velocity)
        return M, h

    def dynamics_reference(self, q, v):
        """The same M^, h^ from the general laws (slow; for tests)."""
        M, h = mass_matrix_and_bias(q, v, self.params)
        a11, a22, a66 = self.hull_added
        c, s = math.cos(q[2]), math.sin(q[2])
        u, w, r = c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]
        M[0, 0] += a11 * c * c + a22 * s * s
        M[1, 1] += a11 * s * s + a22 * c * c
        M[0, 1] += (a11 - a22) * c * s
        M[1, 0] = M[0, 1]
        M[2, 2] += a66
        fb0, fb1 = (a11 - a22) * r * w, (a11 - a22) * r * u
        h[0] += c * fb0 - s * fb1
        h[1] += s * fb0 + c * fb1
        h[2] += (a22 - a11) * u * w
        if self.drag is not None:
            h -= np.asarray(drag_generalized_force(list(q), list(v), (0.0, 0.0), self.drag, self.params, SCALAR_OPS))
        if self.friction is not None:
            fr = self.friction
            for i in range(2):
                h[3 + i] -= friction_torque(v[3 + i], fr.coulomb[i], fr.viscous[i], fr.smoothing_velocity)
        return M, h


@dataclasses.dataclass
class TaskTerms:
    """Everything the task-space controllers need at one sample."""

    mu: np.ndarray  # end-effector position (2,), m, W
    mu_dot: np.ndarray  # its velocity (2,), m/s
    Lambda: np.ndarray  # task inertia (2 x 2), kg
    eta: np.ndarray  # task bias force (2,), N
    J: np.ndarray  # task Jacobian (2 x 5)
    tau_null: np.ndarray  # null-space generalized force (5,)


def wrap_angle(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def end_effector_kinematics(q, v, p: RigidBodyParams):
    """(mu, J, Jdot v) of the end effector in scalar math (kinematics.py holds the general
    forms; tests hold them equal)."""
    a0 = q[2]
    a1 = a0 + q[3]
    a2 = a1 + q[4]
    c0, s0, c1, s1, c2, s2 = math.cos(a0), math.sin(a0), math.cos(a1), math.sin(a1), math.cos(a2), math.sin(a2)
    w0 = v[2]
    w1 = w0 + v[3]
    w2 = w1 + v[4]
    mu = np.array([q[0] + p.Lv * c0 + p.L1 * c1 + p.L2 * c2, q[1] + p.Lv * s0 + p.L1 * s1 + p.L2 * s2])
    j4x, j4y = -p.L2 * s2, p.L2 * c2
    j3x, j3y = j4x - p.L1 * s1, j4y + p.L1 * c1
    j2x, j2y = j3x - p.Lv * s0, j3y + p.Lv * c0
    J = np.array([[1.0, 0.0, j2x, j3x, j4x], [0.0, 1.0, j2y, j3y, j4y]])
    jdv = np.array(
        [
            -(p.Lv * c0 * w0 * w0 + p.L1 * c1 * w1 * w1 + p.L2 * c2 * w2 * w2),
            -(p.Lv * s0 * w0 * w0 + p.L1 * s1 * w1 * w1 + p.L2 * s2 * w2 * w2),
        ]
    )
    return mu, J, jdv


def task_terms(model: NominalModel, q, v, q_nominal, kp, kd, posture_integral=(0.0, 0.0, 0.0), ki=(0.0, 0.0, 0.0)) -> TaskTerms:
    """Task-space model and the projected posture force at (q, v).

    One linear solve M^ [X_J, x_h] = [J', h^] gives Lambda = (J X_J)^-1 and
    eta = Lambda (J x_h - Jdot v). The posture force is inverse dynamics in the null space,
    tau_0 = M^ a_0 + h^ with a_0 = -Kp e - Kd e' - Ki integral(e) on [psi, th1, th2]: h^
    carries the vehicle's own drag, which the posture loop must supply to make the vehicle
    follow the arm. Its projection needs no new solve: Jbar' tau_0 = Lambda J (a_0 + x_h).
    """
    q = [float(x) for x in q]
    v = [float(x) for x in v]
    M, h = model.dynamics(q, v)
    mu, J, jdv = end_effector_kinematics(q, v, model.params)
    rhs = np.empty((5, 3))
    rhs[:, :2] = J.T
    rhs[:, 2] = h
    X = np.linalg.solve(M, rhs)
    Lam = _inv2(J @ X[:, :2])
    eta = Lam @ (J @ X[:, 2] - jdv)
    # Posture: heading and joints towards nominal, as an acceleration through M^.
    acc0 = np.zeros(5)
    for i in range(3):
        err = wrap_angle(q[2 + i] - q_nominal[i])
        acc0[2 + i] = -kp[i] * err - kd[i] * v[2 + i] - ki[i] * posture_integral[i]
    # The vehicle moves so that the posture change leaves the end effector in place
    # (J a_0 = 0, J's x, y columns being the identity): a_0 is then a null-space
    # acceleration, and N' (M^ a_0 + h^) produces exactly a_0 in the nominal model.
    acc0[:2] = -(J[:, 2:] @ acc0[2:])
    tau_null = M @ acc0 + h - J.T @ (Lam @ (J @ (acc0 + X[:, 2])))
    return TaskTerms(mu, J @ np.asarray(v), Lam, eta, J, tau_null)


def _inv2(A):
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    return np.array([[A[1, 1], -A[0, 1]], [-A[1, 0], A[0, 0]]]) / det


def generalized_force(terms: TaskTerms, F):
    """tau = J' F + N' tau_0 (5,) for a task-space force F (2,)."""
    return terms.J.T @ np.asarray(F, dtype=float) + terms.tau_null


def body_wrench_and_joint_torques(tau, psi):
    """Split a generalized force into the hull's body wrench [X, Y, N]_B and joint torques."""
    c, s = math.cos(psi), math.sin(psi)
    wrench = np.array([c * tau[0] + s * tau[1], -s * tau[0] + c * tau[1], tau[2]])
    return wrench, np.array([tau[3], tau[4]])
