"""Block `DisturbanceEstimator`: the lumped-disturbance estimator of section 3.2.

    tau^_dis = Upsilon + Gamma mu'                                            (21)
    Upsilon' = -Gamma Lambda^-1 [tau_ct + Upsilon + Gamma mu' - eta]
               - kappa Lambda^-1 S                                            (22)

Lambda, eta are the nominal task inertia and bias (task_model.py), S the feedback signal
(S_PID, or chi for the PID baselines). With the nominal task dynamics
Lambda mu'' + eta = tau_ct + tau_dis, this gives tau~' = -Gamma Lambda^-1 tau~ (+ the kappa
term, and tau_dis'): the estimate converges to a constant disturbance at the rate Gamma
Lambda^-1 (eq. 28). kappa (s_coupling) weights the eq.'s dimensionally loose last term;
see docs/control.md. Forward Euler every h.

    input  tau_ct (2)          the control law's task force (update only: no feedthrough)
    input  mu_dot (2)          task velocity, m/s
    input  feedback (2)        S
    input  task_inertia (4), task_bias (2)
    output tau_dis_hat (2)     N (from the held Upsilon and the current mu')
    state  upsilon (2)         N
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from auvms_drake.scenario import DisturbanceEstimatorConfig


def estimate(upsilon, gamma, mu_dot):
    """tau^_dis = Upsilon + Gamma mu' (eq. 21), floats."""
    return [upsilon[0] + gamma[0] * mu_dot[0], upsilon[1] + gamma[1] * mu_dot[1]]


def upsilon_update(upsilon, gamma, kappa, h, tau_ct, mu_dot, L, bias, S):
    """Upsilon[k+1] by forward Euler on eq. (22); L = Lambda row-major."""
    g, k = gamma, kappa
    # Gamma (tau_ct + Upsilon + Gamma mu' - eta) + kappa S, per axis
    r0 = g[0] * (tau_ct[0] + upsilon[0] + g[0] * mu_dot[0] - bias[0]) + k * S[0]
    r1 = g[1] * (tau_ct[1] + upsilon[1] + g[1] * mu_dot[1] - bias[1]) + k * S[1]
    # Lambda^-1 rhs for the 2 x 2 task inertia, in closed form
    det = L[0] * L[3] - L[1] * L[2]
    return [upsilon[0] - h * (L[3] * r0 - L[1] * r1) / det, upsilon[1] - h * (L[0] * r1 - L[2] * r0) / det]


class DisturbanceEstimator(LeafSystem):
    def __init__(self, cfg: DisturbanceEstimatorConfig, Gamma, period: float, initial_estimate):
        super().__init__()
        self._gamma = [float(g) for g in Gamma]
        self._kappa = cfg.s_coupling
        self._h = period
        self._tau_ct = self.DeclareVectorInputPort("tau_ct", 2)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", 2)
        self._feedback = self.DeclareVectorInputPort("feedback", 2)
        self._inertia = self.DeclareVectorInputPort("task_inertia", 4)
        self._bias = self.DeclareVectorInputPort("task_bias", 2)
        # Zero initial velocity (PAPER.md section 5): Upsilon(0) = tau^_dis(0).
        self._upsilon = self.DeclareDiscreteState(np.asarray(initial_estimate, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort(
            "tau_dis_hat", 2, self._calc, prerequisites_of_calc={self.xd_ticket(), self._mu_dot.ticket()}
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
