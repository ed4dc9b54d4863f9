"""Block `NominalTaskModel`: the controller's model evaluated at the measured state.

Computes task_space.task_terms once per sample (a cache entry) and exposes it:
    input  q_measured (5), v_measured (5)   from the sensors
    output mu (2)                 end-effector position, m, W (forward kinematics)
    output mu_dot (2)             J v, m/s
    output task_inertia (4)       Lambda = (J M^-1 J')^-1, row-major, kg
    output task_bias (2)          eta = Lambda (J M^-1 h^ - Jdot v), N
    output jacobian (10)          J, row-major (2 x 5)
    output null_space_force (5)   N' tau_0, the posture force that leaves mu'' alone
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from auvms_drake.task_space import NominalModel, task_terms


class NominalTaskModel(LeafSystem):
    def __init__(self, model: NominalModel, q_nominal, kp, kd):
        super().__init__()
        self.model = model
        self._q_nominal = list(q_nominal)
        self._kp, self._kd = list(kp), list(kd)
        self.calls = 0
        self._q = self.DeclareVectorInputPort("q_measured", 5)
        self._v = self.DeclareVectorInputPort("v_measured", 5)
        inputs = {self._q.ticket(), self._v.ticket()}
        self._cache = self.DeclareCacheEntry(
            "task_terms",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._compute),
            prerequisites_of_calc=inputs,
        )
        deps = {self._cache.ticket()}
        for name, size, get in (
            ("mu", 2, lambda t: t.mu),
            ("mu_dot", 2, lambda t: t.mu_dot),
            ("task_inertia", 4, lambda t: t.Lambda.ravel()),
            ("task_bias", 2, lambda t: t.eta),
            ("jacobian", 10, lambda t: t.J.ravel()),
            ("null_space_force", 5, lambda t: t.tau_null),
        ):
            self.DeclareVectorOutputPort(name, size, self._make_output(get), prerequisites_of_calc=deps)

    def _compute(self, context, value):
        self.calls += 1
        value.set_value(
            task_terms(self.model, self._q.Eval(context), self._v.Eval(context), self._q_nominal, self._kp, self._kd)
        )

    def _make_output(self, get):
        def calc(context, output):
            output.SetFromVector(get(self._cache.Eval(context)))

        return calc


def unpack_inertia(flat) -> np.ndarray:
    return np.asarray(flat).reshape(2, 2)
