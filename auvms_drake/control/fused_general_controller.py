"""Block `FusedGeneralController`: the general controller sub-diagram in one LeafSystem, for speed.

The same sample as the six blocks that control/controllers.assemble_controller wires for
any AUVMS (simulation/controller.py): DesiredTrajectory, PlantTaskModel, FuzzyPID or
PIDFeedback, TaskSpaceControlLaw, DisturbanceEstimator, GeneralizedForceSplit. It calls the
same functions (trajectory.floats, GeneralTaskModel.terms, fuzzy_pid / pid, control_law,
disturbance_estimator, force_split.ForceSplitMap, Posture.integral_step_from_errors) on the
same floats, so its outputs are bit-identical to the blocks'
(tests/test_fused_general_controller.py). What it saves is the crossing between Drake and
Python: one Python call per sample (its discrete update) instead of the blocks' callbacks,
port evaluations and array conversions. For batches (`controller.implementation: fused`).

The update at t_k computes the commands from the measurement at t_k and stores them in
discrete state; the outputs are C++ state output ports, so they hold u_k from t_k to
t_k+1 by themselves and the plant side needs no ZeroOrderHolds. An initialization event
writes u_0 before the first update, as the blocks' plant-side holds are latched at t = 0
(simulation/build.py).

Sizes: m task axes, nq, nv the nominal plant's, k the posture's held coordinates, na the
joint actuators, w = 6 (floating vehicle) or 3 (planar vehicle).

    input  q_measured (nq), v_measured (nv)   from the sensors
    output body_wrench_B (w)                  N, N m: to the thrust allocation
    output joint_torques (na)                 N m: to the joint motors
    output diagnostics (3m)                   [tau_ct (m), S (m), tau^_dis (m)]
    state  (k + 2m)                           posture integral (rad s), feedback integral
                                              (fuzzy: s; PID: m s), upsilon (N)
    state  (w), (na), (3m)                    the three outputs, held
"""

from __future__ import annotations

import numpy as np

from auvms_drake.control.control_law import law_gains, task_force
from auvms_drake.control.disturbance_estimator import estimate, upsilon_update
from auvms_drake.control.force_split import ForceSplitMap
from auvms_drake.control.fused_sample import FusedSample
from auvms_drake.control.fuzzy_pid import fuzzy_feedback, fuzzy_integral_update, fuzzy_output
from auvms_drake.control.general_task import GeneralTaskModel
from auvms_drake.control.pid import axis_count, pid_feedback, pid_integral_update, task_errors


class FusedGeneralController(FusedSample):
    """Ports in the module docstring.

    law: 'proposed', 'nl-pid' or 'l-pid'; c: the controller branch (Kc, Lambda, Gamma,
    fuzzy, nlpid, lpid, estimator); period: the control sample, s; model: the
    GeneralTaskModel; split: the ForceSplitMap of the nominal plant; trajectory: anything
    with dimension m and floats(t); tau_dis_0: the estimator's initial value (m)."""

    def __init__(self, law, c, period, model: GeneralTaskModel, split: ForceSplitMap, trajectory, tau_dis_0):
        m, nominal = model.m, model.nominal
        axis_count("controller gains", Kc=c.Kc, Lambda=c.Lambda, Gamma=c.Gamma)
        if len(c.Kc) != m or int(trajectory.dimension) != m or split.m != m or len(tau_dis_0) != m:
            raise ValueError(f"fused controller: gains, trajectory, split and estimate need {m} task axes")
        self.law, self.model, self.trajectory = law, model, trajectory
        self._posture, self._split = model.posture, split
        self._m, self._k = m, model.posture.size
        self._fuzzy, self._pid, self._Kc, self._Lambda, self._estimator, self._gamma, self._kappa = law_gains(c, law)
        self._zeros = [0.0] * m
        upsilon0 = np.asarray(tau_dis_0, dtype=float) if self._estimator else np.zeros(m)
        super().__init__(period, np.concatenate([np.zeros(self._k + m), upsilon0]), (split.wrench_size, split.na, 3 * m))
        self._q = self.DeclareVectorInputPort("q_measured", nominal.nq)
        self._v = self.DeclareVectorInputPort("v_measured", model.nv)

    def _sample(self, context):
        """(wrench, torques, diagnostics, next state) of one sample, in the block diagram's
        order (each block's output, then its update)."""
        m, k, h = self._m, self._k, self._h
        q = self._q.Eval(context)
        x = context.get_discrete_state(self._state).get_value().tolist()
        posture_integral, integral, upsilon = x[:k], x[k:k + m], x[k + m:]
        d = self.trajectory.floats(context.get_time())
        terms = self.model.terms(q, self._v.Eval(context), np.asarray(posture_integral))
        mu, mu_dot = terms.mu.tolist(), terms.mu_dot.tolist()
        L, eta = terms.Lambda.ravel().tolist(), terms.eta.tolist()
        if self.law == "proposed":
            u = fuzzy_output(self._fuzzy, d, mu, mu_dot)
            S = fuzzy_feedback(self._fuzzy, u, integral)
            next_integral = fuzzy_integral_update(self._fuzzy, h, integral, u)
        else:
            e, de = task_errors(d, mu, mu_dot)
            S = pid_feedback(self._pid, e, de, integral)
            next_integral = pid_integral_update(self._pid, h, integral, e)
        tau_dis = estimate(upsilon, self._gamma, mu_dot) if self._estimator else self._zeros
        tau_ct = task_force(self.law, self._Kc, self._Lambda, d, mu, mu_dot, S, tau_dis, L, eta)
        split = self._split
        tau = split.generalized_force(terms.J.ravel(), np.array(tau_ct), terms.tau_null)
        wrench, torques = split.split(tau, q)
        next_upsilon = (
            upsilon_update(upsilon, self._gamma, self._kappa, h, tau_ct, mu_dot, L, eta, S)
            if self._estimator else upsilon
        )
        next_posture = self._posture.integral_step_from_errors(posture_integral, terms.posture_error, h)
        return wrench, torques, [*tau_ct, *S, *tau_dis], next_posture + next_integral + next_upsilon



__all__ = ["FusedGeneralController"]
