"""The controller blocks for a task of any dimension m (issue 11, item 1), checked at m = 3
against per-axis computations written here, and the estimator's learning rate in 3-D."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from auvms_drake.control.control_law import TaskSpaceControlLaw
from auvms_drake.control.disturbance_estimator import DisturbanceEstimator, DisturbanceEstimatorConfig, solve, upsilon_update
from auvms_drake.control.fuzzy import infer_scalar
from auvms_drake.control.fuzzy_pid import FuzzyPID, FuzzyPIDConfig
from auvms_drake.control.pid import PIDFeedback, PIDGains
from auvms_drake.control.trajectory import Trajectory
from auvms_drake.control.trajectory_source import DesiredTrajectory
from auvms_drake.scenario import load_scenario

# A task inertia that is neither diagonal nor symmetric: a block that mixes up rows and
# columns, or uses only the diagonal, gives other numbers.
M3 = np.array([[3.0, 0.4, -0.2], [0.7, 2.0, 0.3], [-0.5, 0.1, 4.0]])
D3 = [0.5, -0.2, 1.1, 0.12, -0.05, 0.3, 0.02, -0.01, 0.04]  # [mu_d, mu_d', mu_d'']
MU3, MU_DOT3 = [0.47, -0.18, 1.16], [0.1, -0.02, 0.26]


def _fix(system, values):
    context = system.CreateDefaultContext()
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, np.asarray(value, dtype=float))
    return context


def _errors():
    d = np.array(D3)
    return d[0:3] - MU3, d[3:6] - MU_DOT3, d[6:9]


def test_ports_are_sized_by_the_gain_lists():
    blocks = {
        "fuzzy": FuzzyPID(FuzzyPIDConfig(Ke=[1.0] * 3, Kd=[1.0] * 3, K1=[1.0] * 3, K2=[1.0] * 3), 0.01),
        "pid": PIDFeedback(PIDGains(KP=[1.0] * 3, KI=[1.0] * 3, KD=[1.0] * 3), 0.01),
        "law": TaskSpaceControlLaw("proposed", [1.0] * 3, [1.0] * 3),
        "estimator": DisturbanceEstimator(DisturbanceEstimatorConfig(), [1.0] * 3, 0.01, [0.0] * 3),
    }
    sizes = {"mu_desired": 9, "mu": 3, "mu_dot": 3, "feedback": 3, "tau_dis_hat": 3, "task_inertia": 9,
             "task_bias": 3, "tau_ct": 3, "S_PID": 3, "chi": 3}
    for block in blocks.values():
        ports = [block.get_input_port(i) for i in range(block.num_input_ports())]
        ports += [block.get_output_port(i) for i in range(block.num_output_ports())]
        for port in ports:
            assert port.size() == sizes[port.get_name()], (block, port.get_name())
        assert block.task_dimension == 3


def test_gain_lists_of_different_lengths_are_refused():
    with pytest.raises(ValueError, match="Kd"):
        FuzzyPID(FuzzyPIDConfig(Ke=[1.0] * 3, Kd=[1.0] * 2, K1=[1.0] * 3, K2=[1.0] * 3), 0.01)
    with pytest.raises(ValueError, match="KI"):
        PIDFeedback(PIDGains(KP=[1.0] * 3, KI=[1.0] * 2, KD=[1.0] * 3), 0.01)
    with pytest.raises(ValueError, match="Lambda"):
        TaskSpaceControlLaw("proposed", [1.0] * 3, [1.0] * 2)
    with pytest.raises(ValueError, match="initial estimate"):
        DisturbanceEstimator(DisturbanceEstimatorConfig(), [1.0] * 3, 0.01, [0.0] * 2)


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_control_law_in_3d_against_per_axis_values(law):
    Kc, Lam = np.array([5.0, 4.0, 2.5]), np.array([3.0, 2.0, 1.5])
    feedback, tau_dis, eta = np.array([0.05, -0.03, 0.2]), np.array([1.5, -0.5, 0.8]), np.array([0.7, -0.2, 9.8])
    inputs = {"mu_desired": D3, "mu": MU3, "mu_dot": MU_DOT3, "feedback": feedback, "tau_dis_hat": tau_dis,
              "task_inertia": M3.ravel(), "task_bias": eta}
    e, de, dd = _errors()
    if law == "l-pid":
        expected = feedback - tau_dis
    else:
        mu_r = [dd[i] + 2 * Lam[i] * de[i] + Lam[i] ** 2 * e[i] for i in range(3)]
        a = np.array([mu_r[i] + Kc[i] * feedback[i] for i in range(3)])
        expected = np.array([sum(M3[i, j] * a[j] for j in range(3)) for i in range(3)]) - tau_dis + eta
    block = TaskSpaceControlLaw(law, Kc, Lam)
    np.testing.assert_allclose(block.GetOutputPort("tau_ct").Eval(_fix(block, inputs)), expected, rtol=0, atol=1e-13)


def test_pid_feedback_in_3d_against_per_axis_values():
    g = PIDGains(KP=[3.0, 5.0, 7.0], KI=[1.0, 2.0, 0.5], KD=[0.4, 0.9, 1.3], integral_limit=0.05)
    block = PIDFeedback(g, 0.01)
    context = _fix(block, {"mu_desired": D3, "mu": MU3, "mu_dot": MU_DOT3})
    z = np.array([0.01, -0.02, -0.0499])
    context.SetDiscreteState(z)
    e, de, _ = _errors()
    expected = [g.KP[i] * e[i] + g.KI[i] * z[i] + g.KD[i] * de[i] for i in range(3)]
    np.testing.assert_allclose(block.GetOutputPort("chi").Eval(context), expected, rtol=0, atol=1e-14)
    updated = block.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(updated, [min(max(z[i] + 0.01 * e[i], -0.05), 0.05) for i in range(3)], atol=1e-15)
    assert updated[2] == -0.05  # the third axis hit the anti-windup limit


def test_fuzzy_pid_in_3d_against_per_axis_values():
    cfg = FuzzyPIDConfig(Ke=[10.0, 5.0, 2.0], Kd=[2.0, 1.0, 3.0], K1=[0.3, 0.2, 0.6], K2=[0.9, 0.7, 0.1],
                         integral_limit=0.02)
    block = FuzzyPID(cfg, 0.01)
    context = _fix(block, {"mu_desired": D3, "mu": MU3, "mu_dot": MU_DOT3})
    integral = np.array([0.01, -0.0199, 0.005])
    context.SetDiscreteState(integral)
    e, de, _ = _errors()
    u = [infer_scalar(cfg.Ke[i] * e[i], cfg.Kd[i] * de[i]) for i in range(3)]
    expected = [cfg.K1[i] * u[i] + cfg.K2[i] * integral[i] for i in range(3)]
    np.testing.assert_allclose(block.GetOutputPort("S_PID").Eval(context), expected, rtol=0, atol=1e-14)
    updated = block.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(updated, [min(max(integral[i] + 0.01 * u[i], -0.02), 0.02) for i in range(3)], atol=1e-15)


def test_estimator_step_in_3d_against_a_numpy_solve():
    cfg = DisturbanceEstimatorConfig(s_coupling=0.5)
    h, Gamma, ups0 = 0.01, np.array([2.0, 3.0, 0.5]), np.array([0.4, -0.1, 2.0])
    block = DisturbanceEstimator(cfg, Gamma, h, ups0)
    tau_ct, mu_dot, S, eta = np.array([1.0, -2.0, 30.0]), np.array(MU_DOT3), np.array([0.05, 0.01, -0.2]), np.array([0.3, 0.1, 29.0])
    context = _fix(block, {"tau_ct": tau_ct, "mu_dot": mu_dot, "feedback": S, "task_inertia": M3.ravel(), "task_bias": eta})
    np.testing.assert_allclose(block.GetOutputPort("tau_dis_hat").Eval(context),
                               [ups0[i] + Gamma[i] * mu_dot[i] for i in range(3)], rtol=0, atol=1e-15)
    # eq. 22: Upsilon' = -Gamma Lambda^-1 w - kappa Lambda^-1 S, w = tau_ct + Upsilon + Gamma mu' - eta
    w = [tau_ct[i] + ups0[i] + Gamma[i] * mu_dot[i] - eta[i] for i in range(3)]
    rate = np.diag(Gamma) @ np.linalg.solve(M3, w) + 0.5 * np.linalg.solve(M3, S)
    updated = block.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(updated, ups0 - h * rate, rtol=0, atol=1e-14)


@pytest.mark.parametrize("m", [1, 2, 3, 4, 6])
def test_plain_float_solve_against_numpy(m):
    rng = np.random.default_rng(m)
    for _ in range(20):
        A = rng.normal(size=(m, m)) + m * np.eye(m) * rng.choice([0.0, 1.0])
        if m > 1:
            A[0, 0] = 0.0  # needs a row swap
        r = rng.normal(size=m)
        np.testing.assert_allclose(solve(A.ravel().tolist(), r.tolist()), np.linalg.solve(A, r), rtol=1e-9, atol=1e-9)
    with pytest.raises(ValueError, match="singular"):
        solve([0.0] * (m * m) if m == 1 else [1.0] * (m * m), [1.0] * m)  # zero, or rank 1


@pytest.mark.parametrize("equal_gains", [True, False])
def test_planar_estimator_step_is_eq_22(equal_gains):
    # upsilon_update keeps the planar closed-form 2 x 2 inverse (Lambda^-1 Gamma w, equal to
    # Gamma Lambda^-1 w when Gamma = g I); with unequal gains it must still be eq. 22.
    rng = np.random.default_rng(3)
    for _ in range(50):
        A = rng.normal(size=(2, 2)) + 3 * np.eye(2)
        ups, tau_ct, mu_dot, S, bias = [rng.normal(size=2) for _ in range(5)]
        gamma = np.full(2, 2.5) if equal_gains else np.array([2.0, 7.0])
        got = upsilon_update(ups.tolist(), gamma.tolist(), 0.7, 0.01, tau_ct.tolist(), mu_dot.tolist(),
                             A.ravel().tolist(), bias.tolist(), S.tolist())
        w = tau_ct + ups + gamma * mu_dot - bias
        expected = ups - 0.01 * (np.diag(gamma) @ np.linalg.solve(A, w) + 0.7 * np.linalg.solve(A, S))
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-14)


# ---------------------------------------------------------------- the estimator's rate in 3-D
LAMBDA = np.array([[4.0, 0.5, -0.3], [0.5, 3.0, 0.2], [-0.3, 0.2, 5.0]])  # kg, SPD, coupled
ETA = np.array([0.2, -0.1, 9.0])  # N (weight-like bias on z)
F = np.array([3.0, -2.0, 1.5])  # the constant injected end-effector force, N
TAU_CT = np.array([0.5, 1.0, 8.0])  # N, constant
GAMMA = np.array([2.0, 3.0, 1.5])


def _estimator_on_nominal_task_dynamics(h, kappa, S, t_end, every):
    """tau^_dis(t) of the block driven by Lambda mu'' + eta = tau_ct + F (a Drake Integrator
    holds mu'), sampled every `every` s; and tau^_dis(0)."""
    b = DiagramBuilder()
    est = b.AddSystem(DisturbanceEstimator(DisturbanceEstimatorConfig(s_coupling=kappa), GAMMA, h, [0.5, -1.0, 0.2]))
    accel = b.AddSystem(ConstantVectorSource(np.linalg.solve(LAMBDA, TAU_CT + F - ETA)))
    mu_dot = b.AddSystem(Integrator(3))
    b.Connect(accel.get_output_port(), mu_dot.get_input_port())
    for name, value in {"tau_ct": TAU_CT, "feedback": S, "task_inertia": LAMBDA.ravel(), "task_bias": ETA}.items():
        source = b.AddSystem(ConstantVectorSource(np.asarray(value, dtype=float)))
        b.Connect(source.get_output_port(), est.GetInputPort(name))
    b.Connect(mu_dot.get_output_port(), est.GetInputPort("mu_dot"))
    diagram = b.Build()
    sim = Simulator(diagram)
    context = sim.get_mutable_context()
    mu_dot.set_integral_value(mu_dot.GetMyMutableContextFromRoot(context), [0.1, -0.2, 0.05])
    sim.Initialize()
    out = est.GetOutputPort("tau_dis_hat")
    times = np.arange(0.0, t_end + 1e-9, every)
    values = []
    for t in times:
        if t > 0.0:  # (AdvanceTo(0) would already take the update at 0)
            sim.AdvanceTo(t)
        values.append(out.Eval(est.GetMyContextFromRoot(context)).copy())
    return times, np.array(values)


def test_estimator_learns_a_constant_3d_force_at_the_rate_its_gain_predicts():
    # Nominal task dynamics: tau^' = Gamma Lambda^-1 (F - tau^), so the error decays as
    # expm(-Gamma Lambda^-1 t) (eq. 28). The block samples every h with forward Euler: at
    # t_k the error is (I - h Gamma Lambda^-1)^k e0 exactly, within O(h) of the exponential.
    h = 0.001
    times, est = _estimator_on_nominal_task_dynamics(h, 0.0, [0.3, -0.4, 0.2], 6.0, 0.25)
    e0 = F - est[0]
    A = np.diag(GAMMA) @ np.linalg.inv(LAMBDA)
    # expm(-A t) by eigen-decomposition: A = Gamma^1/2 (Gamma^1/2 Lambda^-1 Gamma^1/2) Gamma^-1/2
    # is similar to a symmetric positive definite matrix, so real, positive, distinct rates.
    rates, V = np.linalg.eig(A)
    assert np.all(np.isreal(rates)) and np.all(rates.real > 0)
    rates, V = rates.real, V.real
    V_inv = np.linalg.inv(V)
    for t, value in zip(times, est):
        k = int(round(t / h))
        np.testing.assert_allclose(F - value, np.linalg.matrix_power(np.eye(3) - h * A, k) @ e0, rtol=0, atol=1e-9)
        np.testing.assert_allclose(F - value, V @ (np.exp(-rates * t) * (V_inv @ e0)), rtol=0, atol=2e-3 * np.linalg.norm(e0))
    # It really learned the force (slowest rate ~0.3/s: about exp(-1.8) left after 6 s).
    assert np.linalg.norm(F - est[-1]) < 0.25 * np.linalg.norm(e0)


def test_estimator_s_coupling_offsets_the_learned_force():
    # With kappa S in eq. 22 and a constant S: tau^' = Gamma Lambda^-1 (F - tau^) - kappa
    # Lambda^-1 S, whose fixed point is tau^ = F - kappa Lambda Gamma^-1 Lambda^-1 S.
    S = np.array([0.3, -0.4, 0.2])
    _, est = _estimator_on_nominal_task_dynamics(0.01, 0.5, S, 80.0, 80.0)
    offset = 0.5 * LAMBDA @ np.diag(1 / GAMMA) @ np.linalg.solve(LAMBDA, S)
    np.testing.assert_allclose(est[-1], F - offset, atol=1e-6)


def test_desired_trajectory_outputs_a_3d_path():
    # The BlueROV2 study's path (its scenario file), from a tool point.
    path = Trajectory(load_scenario("bluerov2_heavy_alpha").controller.trajectory, [0.2, -0.1, -1.0])
    assert path.dimension == 3 and path.end_time == 60.0
    block = DesiredTrajectory(path)
    assert block.GetOutputPort("mu_desired").size() == 9
    context = block.CreateDefaultContext()
    for t in (0.0, 5.0, 17.3, 28.0, 59.9, 70.0):
        context.SetTime(t)
        np.testing.assert_array_equal(block.GetOutputPort("mu_desired").Eval(context), path.floats(t))
