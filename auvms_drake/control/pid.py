"""Block `PIDFeedback`: chi_PID of eq. (44), the feedback of the two PID baselines.

    chi = KP e + KI z + KD e',   z[k+1] = clip(z[k] + h e, -z_max, z_max)

    input  mu_desired (6), mu (2), mu_dot (2)
    output chi (2)
    state  integral (2)     z, the integrated position error, m s
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.scenario import PIDGains


def task_errors(d, mu, mu_dot):
    """(e, e') = (mu_d - mu, mu_d' - mu') as float lists."""
    return [d[0] - mu[0], d[1] - mu[1]], [d[2] - mu_dot[0], d[3] - mu_dot[1]]


def pid_feedback(g: PIDGains, e, de, z):
    """chi = KP e + KI z + KD e'."""
    return [g.KP[i] * e[i] + g.KI[i] * z[i] + g.KD[i] * de[i] for i in range(2)]


def clipped_integral_step(integral, h, rate, limit):
    """Forward Euler with anti-windup, per entry: clip(I + h rate, -limit, limit).

    The one integrator of every PID-like loop here: this feedback, the fuzzy PID's
    integral of u_f and the null-space posture loop."""
    return [min(max(z + h * r, -limit), limit) for z, r in zip(integral, rate)]


def pid_integral_update(g: PIDGains, h, z, e):
    """z[k+1] = clip(z[k] + h e, +/- integral_limit)."""
    return clipped_integral_step(z, h, e, g.integral_limit)


class PIDFeedback(LeafSystem):
    def __init__(self, gains: PIDGains, period: float):
        super().__init__()
        self._g = gains
        self._h = period
        self._desired = self.DeclareVectorInputPort("mu_desired", 6)
        self._mu = self.DeclareVectorInputPort("mu", 2)
        self._mu_dot = self.DeclareVectorInputPort("mu_dot", 2)
        self._integral = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("chi", 2, self._calc)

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
