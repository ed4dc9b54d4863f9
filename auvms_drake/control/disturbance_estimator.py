"""Block `DisturbanceEstimator`: the lumped-disturbance estimator of section 3.2, per task axis.

    tau^_dis = Upsilon + Gamma mu'                                            (21)
    Upsilon' = -Gamma Lambda^-1 [tau_ct + Upsilon + Gamma mu' - eta]
               - kappa Lambda^-1 S                                            (22)

Lambda, eta are the nominal task inertia and bias (task_model.py), S the feedback signal
(S_PID, or chi for the PID baselines). With the nominal task dynamics
Lambda mu'' + eta = tau_ct + tau_dis, this gives tau~' = -Gamma Lambda^-1 tau~ (+ the kappa
term, and tau_dis'): the estimate converges to a constant disturbance at the rate Gamma
Lambda^-1 (eq. 28). kappa (s_coupling) weights the eq.'s dimensionally loose last term;
see docs/control.md. Forward Euler every h.

Gamma is per task axis (diagonal); a task of m axes has m = len(Gamma) (the planar task
m = 2). Lambda^-1 (...) is a solve each sample (`solve_many`): for m = 2 with equal gains
the planar closed form as it always was (the planar numbers stay bit-identical), the
adjugate in plain floats for m <= 3, numpy's solve above.

    input  tau_ct (m)          the control law's task force (update only: no feedthrough)
    input  mu_dot (m)          task velocity, m/s
    input  feedback (m)        S
    input  task_inertia (m*m)  Lambda row-major
    input  task_bias (m)       eta
    output tau_dis_hat (m)     N (from the held Upsilon and the current mu')
    state  upsilon (m)         N
"""

# No `from __future__ import annotations`: the config dataclass here is loaded by pydrake's
# yaml_load_typed (scenario/tree.py), which needs its field types as types, not strings.

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import LeafSystem

from auvms_drake.control.pid import axis_count


def _f(*values):
    return dc.field(default_factory=lambda: list(values))


@dc.dataclass
class DisturbanceEstimatorConfig:
    """tau^_dis = Upsilon + Gamma mu' with eq. (22)'s update (section 3.2).

    s_coupling multiplies the eq.'s "- M^_mu^-1 S_PID" term (dimensionally loose: read as
    written in SI, 1; 0 gives the plain disturbance observer, see docs/control.md). The
    initial estimate is uniform in +/- initial_range N per force axis, and +/-
    orientation_initial_range N m per orientation axis of a pose task, drawn from the seed.
    """

    enabled: bool = True
    s_coupling: float = 1.0
    initial_range: float = 0.0
    orientation_initial_range: float = 0.0


def estimate(upsilon, gamma, mu_dot):
    """tau^_dis = Upsilon + Gamma mu' (eq. 21), floats; m = len(upsilon)."""
    if len(upsilon) == 2:  # the planar sample, written out (the hot path)
        return [upsilon[0] + gamma[0] * mu_dot[0], upsilon[1] + gamma[1] * mu_dot[1]]
    return [u + g * v for u, g, v in zip(upsilon, gamma, mu_dot)]


def solve_many(L, columns):
    """[x_1, ...] with Lambda x_k = r_k for each r_k in `columns`; Lambda row-major (m*m
    floats), each r_k m floats.

    m <= 3: the adjugate in plain floats (a 3 x 3 costs ~2 us here, numpy's solve ~5 us
    with its allocations); m > 3: numpy.linalg.solve. A singular Lambda (a task
    singularity of the model) raises ValueError."""
    m = len(columns[0])
    if m == 1:
        if L[0] == 0.0:
            raise ValueError("the task inertia Lambda is singular")
        return [[r[0] / L[0]] for r in columns]
    if m == 2:
        a, b, c, d = L
        det = a * d - b * c
        if det == 0.0:
            raise ValueError("the task inertia Lambda is singular")
        return [[(d * r[0] - b * r[1]) / det, (a * r[1] - c * r[0]) / det] for r in columns]
    if m == 3:
        a, b, c, d, e, f, g, h, i = L
        # cofactors of the first row, then the adjugate's entries
        A, B, C = e * i - f * h, f * g - d * i, d * h - e * g
        det = a * A + b * B + c * C
        if det == 0.0:
            raise ValueError("the task inertia Lambda is singular")
        D, E, F = c * h - b * i, a * i - c * g, b * g - a * h
        G, H, I = b * f - c * e, c * d - a * f, a * e - b * d
        return [[(A * x + D * y + G * z) / det, (B * x + E * y + H * z) / det, (C * x + F * y + I * z) / det]
                for x, y, z in columns]
    try:
        x = np.linalg.solve(np.asarray(L, dtype=float).reshape(m, m), np.asarray(columns, dtype=float).T)
    except np.linalg.LinAlgError:
        raise ValueError("the task inertia Lambda is singular") from None
    return x.T.tolist()


def solve(L, r):
    """x with Lambda x = r (solve_many for one column)."""
    return solve_many(L, [r])[0]


def upsilon_update(upsilon, gamma, kappa, h, tau_ct, mu_dot, L, bias, S):
    """Upsilon[k+1] by forward Euler on eq. (22); L = Lambda row-major; m = len(upsilon).

    Gamma Lambda^-1 w in that order: Gamma Lambda^-1 tau~ is what makes the error decay
    (eq. 28), and for per-axis gains that differ, Lambda^-1 Gamma w is another matrix."""
    g, k = gamma, kappa
    m = len(upsilon)
    if m == 2 and g[0] == g[1]:
        # Gamma = g I commutes with Lambda^-1: the planar closed form, Lambda^-1 applied to
        # Gamma (tau_ct + Upsilon + Gamma mu' - eta) + kappa S (the planar numbers).
        r0 = g[0] * (tau_ct[0] + upsilon[0] + g[0] * mu_dot[0] - bias[0]) + k * S[0]
        r1 = g[1] * (tau_ct[1] + upsilon[1] + g[1] * mu_dot[1] - bias[1]) + k * S[1]
        det = L[0] * L[3] - L[1] * L[2]
        return [upsilon[0] - h * (L[3] * r0 - L[1] * r1) / det, upsilon[1] - h * (L[0] * r1 - L[2] * r0) / det]
    w = [tau_ct[i] + upsilon[i] + g[i] * mu_dot[i] - bias[i] for i in range(m)]
    if k == 0.0:
        y = solve(L, w)
        return [upsilon[i] - h * (g[i] * y[i]) for i in range(m)]
    y, z = solve_many(L, [w, S])
    return [upsilon[i] - h * (g[i] * y[i] + k * z[i]) for i in range(m)]


class DisturbanceEstimator(LeafSystem):
    def __init__(self, cfg: DisturbanceEstimatorConfig, Gamma, period: float, initial_estimate):
        super().__init__()
        m = axis_count("estimator gains", Gamma=Gamma)
        if len(initial_estimate) != m:
            raise ValueError(f"estimator initial estimate has {len(initial_estimate)} values, Gamma {m}: one per task axis")
        self.task_dimension = m
        self._gamma = [float(g) for g in Gamma]
        self._kappa = cfg.s_coupling
        self._h = period
        self._tau_ct = self.DeclareVectorInputPort("tau_ct", m)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", m)
        self._feedback = self.DeclareVectorInputPort("feedback", m)
        self._inertia = self.DeclareVectorInputPort("task_inertia", m * m)
        self._bias = self.DeclareVectorInputPort("task_bias", m)
        # Zero initial velocity (PAPER.md section 5): Upsilon(0) = tau^_dis(0).
        self._upsilon = self.DeclareDiscreteState(np.asarray(initial_estimate, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort(
            "tau_dis_hat", m, self._calc, prerequisites_of_calc={self.xd_ticket(), self._mu_dot.ticket()}
        )

    def _calc(self, context, output):
        upsilon = context.get_discrete_state(self._upsilon).get_value().tolist()
        output.SetFromVector(estimate(upsilon, self._gamma, self._mu_dot.Eval(context).tolist()))

    def _update(self, context, discrete_state):
        upsilon = context.get_discrete_state(self._upsilon).get_value().tolist()
        discrete_state.set_value(
            self._upsilon,
            upsilon_update(
                upsilon, self._gamma, self._kappa, self._h, self._tau_ct.Eval(context).tolist(),
                self._mu_dot.Eval(context).tolist(), self._inertia.Eval(context).tolist(),
                self._bias.Eval(context).tolist(), self._feedback.Eval(context).tolist(),
            )
        )
