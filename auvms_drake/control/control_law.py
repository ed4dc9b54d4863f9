"""Block `TaskSpaceControlLaw`: the feed-forward / model-based term and the three laws.

    mu_r'' = mu_d'' + 2 Lambda e' + Lambda^2 e                                   (30)
    proposed: tau_ct = M^_mu (mu_r'' + Kc S_PID) - tau^_dis + eta                (29)
    nl-pid:   tau_ct = M^_mu (mu_r'' + Kc chi)   - tau^_dis + eta                (45)
    l-pid:    tau_ct = chi - tau^_dis                                            (44)

with M^_mu = task_inertia and eta = task_bias (the nominal C, D, G, F terms in task space).

    input  mu_desired (6), mu (2), mu_dot (2)
    input  feedback (2)        S_PID (proposed) or chi (PID baselines)
    input  tau_dis_hat (2)     estimated lumped disturbance, N
    input  task_inertia (4), task_bias (2)
    output tau_ct (2)          task-space force on the end effector, N, W
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.control.controller_names import CONTROLLERS as LAWS


def task_force(law, Kc, Lam, d, mu, mu_dot, feedback, tau_dis, L, bias):
    """tau_ct (2 floats) of eqs. 29-30, 45 or 44 from plain float sequences:
    d = [mu_d, mu_d', mu_d''], L = Lambda row-major, bias = eta."""
    if law == "l-pid":
        return [feedback[0] - tau_dis[0], feedback[1] - tau_dis[1]]
    a = []
    for i in range(2):
        lam = Lam[i]
        e, de = d[i] - mu[i], d[2 + i] - mu_dot[i]
        a.append(d[4 + i] + 2 * lam * de + lam * lam * e + Kc[i] * feedback[i])  # mu_r'' + Kc S
    return [L[0] * a[0] + L[1] * a[1] - tau_dis[0] + bias[0], L[2] * a[0] + L[3] * a[1] - tau_dis[1] + bias[1]]


class TaskSpaceControlLaw(LeafSystem):
    def __init__(self, law: str, Kc, Lambda):
        super().__init__()
        if law not in LAWS:
            raise ValueError(f"unknown control law '{law}'; use one of {', '.join(LAWS)}")
        self.law = law
        self._Kc = [float(k) for k in Kc]
        self._L = [float(k) for k in Lambda]
        self._desired = self.DeclareVectorInputPort("mu_desired", 6)
        self._mu = self.DeclareVectorInputPort("mu", 2)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", 2)
        self._feedback = self.DeclareVectorInputPort("feedback", 2)
        self._tau_dis = self.DeclareVectorInputPort("tau_dis_hat", 2)
        self._inertia = self.DeclareVectorInputPort("task_inertia", 4)
        self._bias = self.DeclareVectorInputPort("task_bias", 2)
        self.DeclareVectorOutputPort("tau_ct", 2, self._calc)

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
