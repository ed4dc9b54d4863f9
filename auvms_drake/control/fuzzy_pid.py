"""Block `FuzzyPID`: the PID-like fuzzy controller of section 3.1 (Fig. 2), per task axis.

    e = mu_d - mu,  e' = mu_d' - mu'
    u_f = FLC(Ke e, Kd e')                       (fuzzy.infer, Table 1)
    S_PID = K1 u_f + K2 I,   I[k+1] = clip(I[k] + h u_f, -I_max, I_max)

K1 u_f is the position-type PD part, K2 I the integrated (velocity-type PI) part; the clip
is the anti-windup. Sampled every h (DeclarePeriodicDiscreteUpdateEvent). One fuzzy
inference per axis, each with its own scaling factors: a task of m axes has
m = len(Ke) = len(Kd) = len(K1) = len(K2) (the planar task m = 2).

    input  mu_desired (3m)  [mu_d, mu_d', mu_d'']
    input  mu (m), mu_dot (m)
    output S_PID (m)        (from the held integral and the current errors)
    state  integral (m)     I, in s
"""

# No `from __future__ import annotations`: the config dataclass here is loaded by pydrake's
# yaml_load_typed (scenario/tree.py), which needs its field types as types, not strings.

import dataclasses as dc
import typing

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from auvms_drake.control.fuzzy import infer_scalar
from auvms_drake.control.pid import axis_count, clipped_integral_step


def _f(*values):
    return dc.field(default_factory=lambda: list(values))


@dc.dataclass
class FuzzyPIDConfig:
    """PID-like fuzzy controller per task axis (section 3.1; OPEN scaling factors).

    u_f = FLC(Ke e, Kd e'),  S_PID = K1 u_f + K2 integral(u_f) dt.
    Defaults match eq. (34)'s S = e' + 2 Lambda e + Lambda^2 integral(e) where the fuzzy
    surface is linear on average (u_f = E + dE at the set peaks): K1 Kd = 1,
    K1 Ke + K2 Kd = 2 Lambda, K2 Ke = Lambda^2, with Ke = 10 /m so that the inputs saturate
    at 10 cm of error (and 0.3 m/s of error rate). integral_limit (anti-windup) bounds
    |integral(u_f)| in s. Per task axis (one value: every axis).
    """

    Ke: typing.List[float] = _f(10.0)
    Kd: typing.List[float] = _f(10.0 / 3.0)
    K1: typing.List[float] = _f(0.3)
    K2: typing.List[float] = _f(0.9)
    integral_limit: float = 20.0


def fuzzy_output(cfg: FuzzyPIDConfig, d, mu, mu_dot):
    """u_f = FLC(Ke e, Kd e') per axis, from float sequences (d = [mu_d, mu_d', ...]; m = len(mu))."""
    m = len(mu)
    Ke, Kd = cfg.Ke, cfg.Kd
    return [infer_scalar(Ke[i] * (d[i] - mu[i]), Kd[i] * (d[m + i] - mu_dot[i])) for i in range(m)]


def fuzzy_feedback(cfg: FuzzyPIDConfig, u, integral):
    """S_PID = K1 u_f + K2 I."""
    K1, K2 = cfg.K1, cfg.K2
    return [K1[i] * u[i] + K2[i] * integral[i] for i in range(len(u))]


def fuzzy_integral_update(cfg: FuzzyPIDConfig, h, integral, u):
    """I[k+1] = clip(I[k] + h u_f, +/- integral_limit), the anti-windup."""
    return clipped_integral_step(integral, h, u, cfg.integral_limit)


class FuzzyPID(LeafSystem):
    def __init__(self, cfg: FuzzyPIDConfig, period: float):
        super().__init__()
        m = axis_count("fuzzy PID gains", Ke=cfg.Ke, Kd=cfg.Kd, K1=cfg.K1, K2=cfg.K2)
        self.task_dimension = m
        self._cfg = cfg
        self._h = period
        self._desired = self.DeclareVectorInputPort("mu_desired", 3 * m)
        self._mu = self.DeclareVectorInputPort("mu", m)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", m)
        self._integral = self.DeclareDiscreteState(m)
        # u_f is needed by the output and by the update at the same sample: compute once.
        self._u = self.DeclareCacheEntry(
            "fuzzy_output",
            ValueProducer(allocate=lambda: AbstractValue.Make([0.0] * m), calc=self._calc_fuzzy),
            prerequisites_of_calc={self._desired.ticket(), self._mu.ticket(), self._mu_dot.ticket()},
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("S_PID", m, self._calc)

    def _calc_fuzzy(self, context, value):
        value.set_value(
            fuzzy_output(
                self._cfg, self._desired.Eval(context).tolist(), self._mu.Eval(context).tolist(),
                self._mu_dot.Eval(context).tolist(),
            )
        )

    def _fuzzy(self, context):
        return self._u.Eval(context)

    def _calc(self, context, output):
        integral = context.get_discrete_state(self._integral).get_value().tolist()
        output.SetFromVector(fuzzy_feedback(self._cfg, self._fuzzy(context), integral))

    def _update(self, context, discrete_state):
        integral = context.get_discrete_state(self._integral).get_value().tolist()
        discrete_state.set_value(
            self._integral,
            fuzzy_integral_update(self._cfg, self._h, integral, self._fuzzy(context))
        )


