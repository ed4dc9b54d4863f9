"""Block `PIDFeedback`: chi_PID of eq. (44), the feedback of the two PID baselines, per task axis.

    chi = KP e + KI z + KD e',   z[k+1] = clip(z[k] + h e, -z_max, z_max)

For a task of m axes (m = len(KP) = len(KI) = len(KD); the planar task has m = 2).

    input  mu_desired (3m)   [mu_d, mu_d', mu_d'']
    input  mu (m), mu_dot (m)
    output chi (m)
    state  integral (m)      z, the integrated position error, m s (rad s for angle axes)
"""

# No `from __future__ import annotations`: the config dataclass here is loaded by pydrake's
# yaml_load_typed (scenario/tree.py), which needs its field types as types, not strings.

import dataclasses as dc
import typing

from pydrake.systems.framework import LeafSystem



def _f(*values):
    return dc.field(default_factory=lambda: list(values))


@dc.dataclass
class PIDGains:
    """chi = KP e + KI integral(e) + KD e' per task axis (eq. 44); integral_limit in m s.
    The defaults are the paper's numbers as printed (3.4, 4, 1): the NL-PID's, read as
    accelerations; the L-PID's force gains must be tuned per vehicle (docs/control.md 7)."""

    KP: typing.List[float] = _f(3.4)
    KI: typing.List[float] = _f(4.0)
    KD: typing.List[float] = _f(1.0)
    integral_limit: float = 1.0


def task_errors(d, mu, mu_dot):
    """(e, e') = (mu_d - mu, mu_d' - mu') as float lists; m = len(mu), d = [mu_d, mu_d', ...]."""
    m = len(mu)
    if m == 2:  # the planar sample: literal lists, no comprehension (the hot path)
        return [d[0] - mu[0], d[1] - mu[1]], [d[2] - mu_dot[0], d[3] - mu_dot[1]]
    return [d[i] - mu[i] for i in range(m)], [d[m + i] - mu_dot[i] for i in range(m)]


def pid_feedback(g: PIDGains, e, de, z):
    """chi = KP e + KI z + KD e', per axis."""
    KP, KI, KD = g.KP, g.KI, g.KD
    return [KP[i] * e[i] + KI[i] * z[i] + KD[i] * de[i] for i in range(len(e))]


def clipped_integral_step(integral, h, rate, limit):
    """Forward Euler with anti-windup, per entry: clip(I + h rate, -limit, limit).

    The one integrator of every PID-like loop here: this feedback, the fuzzy PID's
    integral of u_f and the null-space posture loop."""
    return [min(max(z + h * r, -limit), limit) for z, r in zip(integral, rate)]


def pid_integral_update(g: PIDGains, h, z, e):
    """z[k+1] = clip(z[k] + h e, +/- integral_limit)."""
    return clipped_integral_step(z, h, e, g.integral_limit)


def axis_count(what: str, **gains) -> int:
    """The task dimension m given by per-axis gain lists, which must all have m >= 1 entries;
    a ValueError naming the lists and their lengths otherwise."""
    lengths = {name: len(value) for name, value in gains.items()}
    sizes = set(lengths.values())
    if len(sizes) != 1 or 0 in sizes:
        listed = ", ".join(f"{name} ({n})" for name, n in lengths.items())
        raise ValueError(f"{what}: {listed} need one value per task axis, the same number each")
    return sizes.pop()


class PIDFeedback(LeafSystem):
    def __init__(self, gains: PIDGains, period: float):
        super().__init__()
        m = axis_count("PID gains", KP=gains.KP, KI=gains.KI, KD=gains.KD)
        self.task_dimension = m
        self._g = gains
        self._h = period
        self._desired = self.DeclareVectorInputPort("mu_desired", 3 * m)
        self._mu = self.DeclareVectorInputPort("mu", m)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", m)
        self._integral = self.DeclareDiscreteState(m)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("chi", m, self._calc)

    def _errors(self, context):
        return task_errors(
            self._desired.Eval(context).tolist(), self._mu.Eval(context).tolist(), self._mu_dot.Eval(context).tolist()
        )

    def _calc(self, context, output):
        e, de = self._errors(context)
        z = context.get_discrete_state(self._integral).get_value().tolist()
        output.SetFromVector(pid_feedback(self._g, e, de, z))

    def _update(self, context, discrete_state):
        e, _ = self._errors(context)
        z = context.get_discrete_state(self._integral).get_value().tolist()
        discrete_state.set_value(self._integral, pid_integral_update(self._g, self._h, z, e))
