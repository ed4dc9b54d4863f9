"""Block `TaskSpaceControlLaw`: the feed-forward / model-based term and the three laws.

    mu_r'' = mu_d'' + 2 Lambda e' + Lambda^2 e                                   (30)
    proposed: tau_ct = M^_mu (mu_r'' + Kc S_PID) - tau^_dis + eta                (29)
    nl-pid:   tau_ct = M^_mu (mu_r'' + Kc chi)   - tau^_dis + eta                (45)
    l-pid:    tau_ct = chi - tau^_dis                                            (44)

with M^_mu = task_inertia and eta = task_bias (the nominal C, D, G, F terms in task space).
Kc and Lambda are per task axis (diagonal gains); a task of m axes has m = len(Kc) =
len(Lambda) (the planar task m = 2). M^_mu couples the axes.

    input  mu_desired (3m)     [mu_d, mu_d', mu_d'']
    input  mu (m), mu_dot (m)
    input  feedback (m)        S_PID (proposed) or chi (PID baselines)
    input  tau_dis_hat (m)     estimated lumped disturbance, N
    input  task_inertia (m*m)  M^_mu row-major
    input  task_bias (m)       eta
    output tau_ct (m)          task-space force on the end effector, N, W
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.control.controller_names import CONTROLLERS as LAWS
from auvms_drake.control.pid import axis_count


def task_force(law, Kc, Lam, d, mu, mu_dot, feedback, tau_dis, L, bias):
    """tau_ct (m floats) of eqs. 29-30, 45 or 44 from plain float sequences:
    d = [mu_d, mu_d', mu_d''], L = Lambda row-major (m*m), bias = eta; m = len(feedback)."""
    m = len(feedback)
    if law == "l-pid":
        return [feedback[i] - tau_dis[i] for i in range(m)]
    a = []
    for i in range(m):
        lam = Lam[i]
        e, de = d[i] - mu[i], d[m + i] - mu_dot[i]
        a.append(d[2 * m + i] + 2 * lam * de + lam * lam * e + Kc[i] * feedback[i])  # mu_r'' + Kc S
    if m == 2:  # the planar sample, written out (the hot path)
        return [L[0] * a[0] + L[1] * a[1] - tau_dis[0] + bias[0], L[2] * a[0] + L[3] * a[1] - tau_dis[1] + bias[1]]
    out = []
    for i in range(m):
        row = i * m
        s = L[row] * a[0]  # left to right, as the written-out m = 2 sums
        for j in range(1, m):
            s += L[row + j] * a[j]
        out.append(s - tau_dis[i] + bias[i])
    return out


class TaskSpaceControlLaw(LeafSystem):
    def __init__(self, law: str, Kc, Lambda):
        super().__init__()
        if law not in LAWS:
            raise ValueError(f"unknown control law '{law}'; use one of {', '.join(LAWS)}")
        m = axis_count("control law gains", Kc=Kc, Lambda=Lambda)
        self.task_dimension = m
        self.law = law
        self._Kc = [float(k) for k in Kc]
        self._L = [float(k) for k in Lambda]
        self._desired = self.DeclareVectorInputPort("mu_desired", 3 * m)
        self._mu = self.DeclareVectorInputPort("mu", m)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", m)
        self._feedback = self.DeclareVectorInputPort("feedback", m)
        self._tau_dis = self.DeclareVectorInputPort("tau_dis_hat", m)
        self._inertia = self.DeclareVectorInputPort("task_inertia", m * m)
        self._bias = self.DeclareVectorInputPort("task_bias", m)
        self.DeclareVectorOutputPort("tau_ct", m, self._calc)

    def _calc(self, context, output):
        # Each input once, as floats: indexing a numpy array costs ~0.15 us per element.
        feedback = self._feedback.Eval(context).tolist()
        tau_dis = self._tau_dis.Eval(context).tolist()
        if self.law == "l-pid":
            output.SetFromVector(task_force(self.law, self._Kc, self._L, None, None, None, feedback, tau_dis, None, None))
            return
        output.SetFromVector(
            task_force(
                self.law, self._Kc, self._L, self._desired.Eval(context).tolist(), self._mu.Eval(context).tolist(),
                self._mu_dot.Eval(context).tolist(), feedback, tau_dis, self._inertia.Eval(context).tolist(),
                self._bias.Eval(context).tolist(),
            )
        )


def law_gains(c, law: str):
    """(fuzzy, pid, Kc, Lambda, estimator enabled, Gamma, kappa) of a controller branch for
    one law, as the fused controllers read them (plain float lists)."""
    return (
        c.fuzzy, c.nlpid if law == "nl-pid" else c.lpid, [float(k) for k in c.Kc], [float(k) for k in c.Lambda],
        c.estimator.enabled, [float(g) for g in c.Gamma], c.estimator.s_coupling,
    )
