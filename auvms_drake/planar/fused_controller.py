"""Block `FusedController`: the controller half of Fig. 6 in one LeafSystem, for speed.

The same sample as the block diagram of controllers.py: it calls the same functions
(trajectory, task_space.task_terms, fuzzy_pid / pid, disturbance_estimator, control_law,
redundancy) in the same order on the same floats, so its outputs are bit-identical to the
blocks' (tests/test_fused_controller.py). What it saves is the crossing between Drake and
Python: one Python call per 10 ms sample (its discrete update) instead of ~19 callbacks
and ~35 port evaluations. Use it for batches, where speed matters and the diagram's
drawing does not (`controller.implementation: fused`).

The update at t_k computes the commands from the measurement at t_k and stores them in
discrete state; the outputs are C++ state output ports, so they hold u_k from t_k to
t_k+1 by themselves and the plant side needs no ZeroOrderHolds for them
(`controllers.holds_its_outputs`). An initialization event writes u_0 before the first
update, as the plant-side holds are latched at t = 0 for the blocks.

    input  q_measured (5), v_measured (5)     from the sensors
    output body_wrench_B (3)                  N, N, N m: to the thrust allocator
    output joint_torques (2)                  N m: to the joint motors
    output diagnostics (6)                    [tau_ct (2), S (2), tau^_dis (2)]
    state  (7, FusedState)                    posture integral [psi, th1, th2] (rad s),
                                              feedback integral [x, y] (fuzzy: s; PID: m s),
                                              upsilon [x, y] (N)
    state  (3), (2), (6)                      the three outputs, held
"""

from __future__ import annotations

from pydrake.common.containers import namedview

from auvms_drake.control.control_law import law_gains, task_force
from auvms_drake.control.disturbance_estimator import estimate, upsilon_update
from auvms_drake.control.fused_sample import FusedSample
from auvms_drake.control.fuzzy_pid import fuzzy_feedback, fuzzy_integral_update, fuzzy_output
from auvms_drake.control.pid import pid_feedback, pid_integral_update, task_errors
from auvms_drake.planar.redundancy import split_task_force
from auvms_drake.planar.task_model import posture_integral_update
from auvms_drake.planar.task_space import task_terms

FusedState = namedview(
    "FusedState", ["posture_psi", "posture_th1", "posture_th2", "feedback_x", "feedback_y", "upsilon_x", "upsilon_y"]
)


class FusedController(FusedSample):
    """law: 'proposed', 'nl-pid' or 'l-pid'; model: the planar NominalModel; trajectory: the
    2-axis path; c: the controller branch (per-axis gains sized to 2); period: s; q_nominal:
    the posture [psi, th1, th2] to hold; posture: (kp, kd, ki, integral_limit) on it;
    initial_estimate: the estimator's initial value (2)."""

    def __init__(self, law, model, trajectory, c, period, q_nominal, posture, initial_estimate):
        x0 = FusedState.Zero()
        if c.estimator.enabled:
            x0.upsilon_x, x0.upsilon_y = (float(u) for u in initial_estimate)
        super().__init__(period, x0[:], (3, 2, 6))
        self.law, self.model, self.trajectory = law, model, trajectory
        self._q_nominal = [float(x) for x in q_nominal]
        kp, kd, ki, self._posture_limit = posture
        self._kp, self._kd, self._ki = list(kp), list(kd), list(ki)
        self._fuzzy, self._pid, self._Kc, self._Lambda, self._estimator, self._gamma, self._kappa = law_gains(c, law)
        self._q = self.DeclareVectorInputPort("q_measured", 5)
        self._v = self.DeclareVectorInputPort("v_measured", 5)

    def _sample(self, context):
        """(wrench, torques, diagnostics, next state) of one sample, in the block
        diagram's order."""
        q = self._q.Eval(context).tolist()
        v = self._v.Eval(context).tolist()
        x = context.get_discrete_state(self._state).get_value().tolist()
        posture, integral, upsilon = x[0:3], x[3:5], x[5:7]
        d = self.trajectory.floats(context.get_time())
        terms = task_terms(self.model, q, v, self._q_nominal, self._kp, self._kd, posture, self._ki)
        mu, mu_dot = terms.mu, terms.mu_dot
        if self.law == "proposed":
            u = fuzzy_output(self._fuzzy, d, mu, mu_dot)
            S = fuzzy_feedback(self._fuzzy, u, integral)
            next_integral = fuzzy_integral_update(self._fuzzy, self._h, integral, u)
        else:
            e, de = task_errors(d, mu, mu_dot)
            S = pid_feedback(self._pid, e, de, integral)
            next_integral = pid_integral_update(self._pid, self._h, integral, e)
        tau_dis = estimate(upsilon, self._gamma, mu_dot) if self._estimator else [0.0, 0.0]
        tau_ct = task_force(self.law, self._Kc, self._Lambda, d, mu, mu_dot, S, tau_dis, terms.Lambda_flat, terms.eta)
        wrench, torques = split_task_force(terms.J_flat, tau_ct, terms.tau_null, q[2])
        next_upsilon = (
            upsilon_update(upsilon, self._gamma, self._kappa, self._h, tau_ct, mu_dot, terms.Lambda_flat, terms.eta, S)
            if self._estimator else upsilon
        )
        next_state = posture_integral_update(posture, q, self._q_nominal, self._h, self._posture_limit) + next_integral + next_upsilon
        return wrench, torques, [*tau_ct, *S, *tau_dis], next_state
