"""The true lumped task-space disturbance of a logged run: what the estimator estimates.

The estimator (disturbance_estimator.py, eqs. 21-22) assumes the nominal task dynamics

    Lambda^(q) mu'' + eta^(q, v) = tau_ct + tau_dis                      (11)

so the quantity it estimates is defined along the true motion as

    tau_dis(t) = Lambda^(q) mu'' + eta^(q, v) - tau_ct(t)

with Lambda^, eta^ the controller's nominal task model (task_space.task_terms) evaluated
at the true state, mu'' the true end-effector acceleration and tau_ct the commanded task
force (held over each control period). tau_dis lumps everything that the nominal model
driven by the command does not explain: the external disturbance, the current, the
parametric error, the actuators' lags and limits, the body wrench held in the body frame
while the hull turns, and the null-space force's leak through the model error.

Reconstruction, per control interval [t_k, t_k+1] (tau_ct = c_k constant there):

    tau_dis_k = Lambda^(q_m) (mu'_k+1 - mu'_k) / h + eta^(q_m, v_m) - c_k,
    mu'_k = J(q_k) v_k,   q_m = (q_k + q_k+1) / 2,   v_m = (v_k + v_k+1) / 2

the interval mean of tau_dis to O(h^2). Differencing mu' across an interval, never
across a sample, keeps the jump of mu'' at each sample (the command changes there) out
of the result; a central difference over two intervals would smear it.

Log layout (simulate.timeseries): the held signals tau_ct, feedback and tau_dis_hat in
row k + 1 are those computed at t_k and in effect over [t_k, t_k+1] (a logger samples a
held value just before the hold updates); row 0 repeats row 1. `reconstruct` returns its
result in the same layout, so row k of tau_dis compares with row k of tau_dis_hat.

Pure numerics (numpy and the nominal model); no Drake systems. `reconstruct_general` does the
same for any AUVMS with the general task model (a second MultibodyPlant, evaluated only).
"""

from __future__ import annotations

import numpy as np

from auvms_drake.planar.task_space import NominalModel, task_terms

_ZERO3 = (0.0, 0.0, 0.0)


def task_velocity_and_model(model: NominalModel, q, v):
    """(mu' (2,), Lambda^ (2, 2), eta^ (2,)) of the nominal model at one state."""
    terms = task_terms(model, q, v, _ZERO3, _ZERO3, _ZERO3)
    return np.asarray(terms.mu_dot), terms.Lambda, np.asarray(terms.eta)


def task_velocity(q, v, params) -> np.ndarray:
    """mu' = J(q) v (n, 2) for rows of q, v: the end effector's velocity in W."""
    a0 = q[:, 2]
    a1 = a0 + q[:, 3]
    a2 = a1 + q[:, 4]
    w0 = v[:, 2]
    w1 = w0 + v[:, 3]
    w2 = w1 + v[:, 4]
    terms = [(params.Lv, a0, w0), (params.L1, a1, w1), (params.L2, a2, w2)]
    return np.column_stack([
        v[:, 0] - sum(L * np.sin(a) * w for L, a, w in terms),
        v[:, 1] + sum(L * np.cos(a) * w for L, a, w in terms),
    ])


def _checked_log(t, q, v, tau_ct):
    """The logged arrays as floats and the sample intervals h; ValueError unless there are two
    or more evenly spaced samples."""
    t, q, v, tau_ct = (np.asarray(x, dtype=float) for x in (t, q, v, tau_ct))
    if len(t) < 2:
        raise ValueError("reconstruct needs at least two samples")
    h = np.diff(t)
    if not np.allclose(h, h[0], rtol=1e-6, atol=1e-12):
        raise ValueError("reconstruct needs evenly spaced samples (the log period)")
    return t, q, v, tau_ct, h


def reconstruct(t, q, v, tau_ct, model: NominalModel) -> np.ndarray:
    """tau_dis (N, one row per sample, held-signal layout; see the module docstring).

    t (n,), q and v (n, 5): the true state logged every control period; tau_ct (n, 2):
    the logged command (row k + 1 in effect over [t_k, t_k+1]).
    """
    t, q, v, tau_ct, h = _checked_log(t, q, v, tau_ct)
    n = len(t)
    mu_dot = task_velocity(q, v, model.params)
    q_mid = 0.5 * (q[1:] + q[:-1])
    v_mid = 0.5 * (v[1:] + v[:-1])
    out = np.empty((n, 2))
    for k in range(n - 1):
        _, Lambda, eta = task_velocity_and_model(model, q_mid[k].tolist(), v_mid[k].tolist())
        out[k + 1] = Lambda @ ((mu_dot[k + 1] - mu_dot[k]) / h[k]) + eta - tau_ct[k + 1]
    out[0] = out[1]
    return out


def reconstruct_general(t, q, v, tau_ct, model) -> np.ndarray:
    """tau_dis of a run of any AUVMS (a 3-D vehicle), as `reconstruct` with the controller's
    general task model (control/general_task.GeneralTaskModel): mu'_k = J(q_k) v_k and
    Lambda^, eta^ at the interval's mid state, whose quaternions are renormalised. Same
    layout and arguments as `reconstruct`, with q (n, nq), v (n, nv), tau_ct (n, m)."""
    t, q, v, tau_ct, h = _checked_log(t, q, v, tau_ct)
    n = len(t)
    integral = np.zeros(model.posture.size)  # the posture integral does not enter Lambda^, eta^, mu'
    mu_dot = np.empty((n, tau_ct.shape[1]))
    for k in range(n):  # mu' = J v needs the task's kinematics only, not the dynamics terms
        model.nominal.set_state(q[k], v[k])
        mu_dot[k] = model.task.evaluate(model.nominal.context, v[k])[1]
    quaternions = [qs for qs, *_ in model.posture.attitudes]
    out = np.empty((n, tau_ct.shape[1]))
    for k in range(n - 1):
        q_mid = 0.5 * (q[k + 1] + q[k])
        for qs in quaternions:
            q_mid[qs:qs + 4] /= np.linalg.norm(q_mid[qs:qs + 4])
        terms = model.terms(q_mid, 0.5 * (v[k + 1] + v[k]), integral)
        out[k + 1] = terms.Lambda @ ((mu_dot[k + 1] - mu_dot[k]) / h[k]) + terms.eta - tau_ct[k + 1]
    out[0] = out[1]
    return out


def model_for(scenario, params=None) -> NominalModel:
    """The controller's nominal model of a scenario (as controllers.make_controller builds it)."""
    from auvms_drake.planar.kinematics import RigidBodyParams

    c = scenario.controller
    return NominalModel.from_plant(
        params if params is not None else RigidBodyParams(), scenario.drag, scenario.added_mass,
        scenario.joint_friction, c.uncertainty, c.uncertainty_factors,
    )


__all__ = ["reconstruct", "reconstruct_general", "task_velocity", "task_velocity_and_model", "model_for"]
