"""Block `FuzzyPID`: the PID-like fuzzy controller of section 3.1 (Fig. 2), per task axis.

    e = mu_d - mu,  e' = mu_d' - mu'
    u_f = FLC(Ke e, Kd e')                       (fuzzy.infer, Table 1)
    S_PID = K1 u_f + K2 I,   I[k+1] = clip(I[k] + h u_f, -I_max, I_max)

K1 u_f is the position-type PD part, K2 I the integrated (velocity-type PI) part; the clip
is the anti-windup. Sampled every h (DeclarePeriodicDiscreteUpdateEvent).

    input  mu_desired (6)   [mu_d, mu_d', mu_d'']
    input  mu (2), mu_dot (2)
    output S_PID (2)        (from the held integral and the current errors)
    state  integral (2)     I, in s
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from auvms_drake.fuzzy import infer_scalar
from auvms_drake.scenario import FuzzyPIDConfig


class FuzzyPID(LeafSystem):
    def __init__(self, cfg: FuzzyPIDConfig, period: float):
        super().__init__()
        self._cfg = cfg
        self._h = period
        self._desired = self.DeclareVectorInputPort("mu_desired", 6)
        self._mu = self.DeclareVectorInputPort("mu", 2)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", 2)
        self._integral = self.DeclareDiscreteState(2)
        # u_f is needed by the output and by the update at the same sample: compute once.
        self._u = self.DeclareCacheEntry(
            "fuzzy_output",
            ValueProducer(allocate=lambda: AbstractValue.Make([0.0, 0.0]), calc=self._calc_fuzzy),
            prerequisites_of_calc={self._desired.ticket(), self._mu.ticket(), self._mu_dot.ticket()},
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("S_PID", 2, self._calc)

    def _calc_fuzzy(self, context, value):
        d = self._desired.Eval(context).tolist()
        mu = self._mu.Eval(context).tolist()
        mu_dot = self._mu_dot.Eval(context).tolist()
        c = self._cfg
        value.set_value([infer_scalar(c.Ke[i] * (d[i] - mu[i]), c.Kd[i] * (d[2 + i] - mu_dot[i])) for i in range(2)])

    def _fuzzy(self, context):
        return self._u.Eval(context)

    def _calc(self, context, output):
        u = self._fuzzy(context)
        integral = context.get_discrete_state(self._integral).get_value().tolist()
        c = self._cfg
        output.SetFromVector([c.K1[i] * u[i] + c.K2[i] * integral[i] for i in range(2)])

    def _update(self, context, discrete_state):
        u = self._fuzzy(context)
        integral = context.get_discrete_state(self._integral).get_value().tolist()
        limit = self._cfg.integral_limit
        discrete_state.get_mutable_vector(self._integral).SetFromVector(
            [min(max(integral[i] + self._h * u[i], -limit), limit) for i in range(2)]
        )


