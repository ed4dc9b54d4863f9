"""Block `NominalTaskModel`: the controller's model evaluated at the measured state.

Computes task_space.task_terms once per sample (a cache entry) and exposes it:
    input  q_measured (5), v_measured (5)   from the sensors
    output mu (2)                 end-effector position, m, W (forward kinematics)
    output mu_dot (2)             J v, m/s
    output task_inertia (4)       Lambda = (J M^-1 J')^-1, row-major, kg
    output task_bias (2)          eta = Lambda (J M^-1 h^ - Jdot v), N
    output jacobian (10)          J, row-major (2 x 5)
    output null_space_force (5)   N' tau_0, the posture force that leaves mu'' alone
    state  posture_integral (3)   integral of the (psi, th1, th2) posture error, rad s
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from auvms_drake.control.pid import clipped_integral_step
from auvms_drake.planar.task_space import NominalModel, task_terms, wrap_angle


def posture_integral_update(integral, q, q_nominal, h, limit):
    """Forward Euler on the (psi, th1, th2) posture error, clipped to +/- limit (rad s)."""
    errors = [wrap_angle(q[2 + i] - q_nominal[i]) for i in range(3)]
    return clipped_integral_step(integral, h, errors, limit)


class NominalTaskModel(LeafSystem):
    def __init__(self, model: NominalModel, q_nominal, kp, kd, ki=(0.0, 0.0, 0.0), integral_limit=1.0, period=0.01):
        super().__init__()
        self.model = model
        self._q_nominal = list(q_nominal)
        self._kp, self._kd, self._ki = list(kp), list(kd), list(ki)
        self._limit = integral_limit
        self._h = period
        self._q = self.DeclareVectorInputPort("q_measured", 5)
        self._v = self.DeclareVectorInputPort("v_measured", 5)
        # Integral of the posture error (rad s), forward Euler at the control period.
        self._posture_integral = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        inputs = {self._q.ticket(), self._v.ticket(), self.xd_ticket()}
        self._cache = self.DeclareCacheEntry(
            "task_terms",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._compute),
            prerequisites_of_calc=inputs,
        )
        deps = {self._cache.ticket()}
        for name, size, get in (
            ("mu", 2, lambda t: t.mu),
            ("mu_dot", 2, lambda t: t.mu_dot),
            ("task_inertia", 4, lambda t: t.Lambda_flat),
            ("task_bias", 2, lambda t: t.eta),
            ("jacobian", 10, lambda t: t.J_flat),
            ("null_space_force", 5, lambda t: t.tau_null),
        ):
            self.DeclareVectorOutputPort(name, size, self._make_output(get), prerequisites_of_calc=deps)

    def _compute(self, context, value):
        integral = context.get_discrete_state(self._posture_integral).get_value().tolist()
        value.set_value(
            task_terms(
                self.model, self._q.Eval(context).tolist(), self._v.Eval(context).tolist(), self._q_nominal, self._kp, self._kd,
                integral, self._ki,
            )
        )

    def _update(self, context, discrete_state):
        q = self._q.Eval(context).tolist()
        integral = context.get_discrete_state(self._posture_integral).get_value().tolist()
        discrete_state.set_value(
            self._posture_integral,
            posture_integral_update(integral, q, self._q_nominal, self._h, self._limit)
        )

    def _make_output(self, get):
        def calc(context, output):
            output.SetFromVector(get(self._cache.Eval(context)))

        return calc
