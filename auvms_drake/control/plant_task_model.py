"""Block `PlantTaskModel`: the controller's model of any AUVMS at the measured state.

The general form of planar/task_model.NominalTaskModel (same port names): computes
general_task.GeneralTaskModel.terms once per sample (a cache entry) and exposes it.
m = the task's axes, nq, nv = the plant's, k = the posture's held coordinates.

    input  q_measured (nq), v_measured (nv)   from the sensors
    output mu (m)                 task position (point in W, m; pose: [p_WP; phi_W], m and rad)
    output mu_dot (m)             J v (m/s; pose: [v_WP; w_WF])
    output task_inertia (m*m)     Lambda = (J M^-1 J')^-1, row-major
    output task_bias (m)          eta = Lambda (J M^-1 h^ - Jdot v)
    output jacobian (m*nv)        J, row-major
    output null_space_force (nv)  N' (M^ a_0 + h^), the posture force that leaves mu'' alone
    state  posture_integral (k)   integral of the posture error (posture.Posture.names), rad s,
                                  forward Euler at the control period, clipped
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from auvms_drake.control.general_task import GeneralTaskModel


class PlantTaskModel(LeafSystem):
    """Ports in the module docstring. model: a GeneralTaskModel; period: the control period, s."""

    def __init__(self, model: GeneralTaskModel, period=0.01):
        super().__init__()
        self.model = model
        posture = model.posture
        nq, nv, m = model.nominal.nq, model.nv, model.m
        self._h = float(period)
        self._q = self.DeclareVectorInputPort("q_measured", nq)
        self._v = self.DeclareVectorInputPort("v_measured", nv)
        self._posture_integral = self.DeclareDiscreteState(posture.size)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._cache = self.DeclareCacheEntry(
            "task_terms",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._compute),
            prerequisites_of_calc={self._q.ticket(), self._v.ticket(), self.xd_ticket()},
        )
        deps = {self._cache.ticket()}
        for name, size, get in (
            ("mu", m, lambda t: t.mu),
            ("mu_dot", m, lambda t: t.mu_dot),
            ("task_inertia", m * m, lambda t: t.Lambda.ravel()),
            ("task_bias", m, lambda t: t.eta),
            ("jacobian", m * nv, lambda t: t.J.ravel()),
            ("null_space_force", nv, lambda t: t.tau_null),
        ):
            self.DeclareVectorOutputPort(name, size, self._make_output(get), prerequisites_of_calc=deps)

    def _compute(self, context, value):
        integral = context.get_discrete_state(self._posture_integral).get_value()
        value.set_value(self.model.terms(self._q.Eval(context), self._v.Eval(context), integral))

    def _update(self, context, discrete_state):
        # The posture error at this sample's q is in the task terms (computed for the
        # outputs at this same sample; evaluated here otherwise).
        integral = context.get_discrete_state(self._posture_integral).get_value().tolist()
        e = self._cache.Eval(context).posture_error
        discrete_state.set_value(self._posture_integral, self.model.posture.integral_step_from_errors(integral, e, self._h))

    def _make_output(self, get):
        def calc(context, output):
            output.SetFromVector(get(self._cache.Eval(context)))

        return calc
