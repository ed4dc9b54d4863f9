"""Task-space control: nominal model, blocks against hand values, closed-loop behaviour."""

import numpy as np
import pytest

from auvms_drake.control.control_law import TaskSpaceControlLaw
from auvms_drake.control.disturbance_estimator import DisturbanceEstimator, DisturbanceEstimatorConfig
from auvms_drake.control.fuzzy import infer_scalar
from auvms_drake.control.fuzzy_pid import FuzzyPID, FuzzyPIDConfig
from auvms_drake.planar.kinematics import forward_kinematics, jacobian, jacobian_dot_times_v
from auvms_drake.planar.parameters import fast_path_parameters
from auvms_drake.planar.redundancy import RedundancyResolution
from auvms_drake.planar.task_space import NominalModel, task_terms
from auvms_drake.simulation import build_simulation, tracking_metrics
from auvms_drake.simulation.plant_model import scenario_plant
from conftest import make_scenario, plant_acceleration, run, without_thruster_lag

# The paper's plant (drag, added mass, joint friction: its water bodies and joints.friction)
# with every other effect off: still water, no disturbance, ideal sensors, no actuator lags.
NOT_THE_PLANT = [
    "current=!ConstantCurrent {velocity_W: [0.0, 0.0, 0.0]}", "disturbances=[]",
    "sensors.noise_enabled=false", "sensors.dynamics_enabled=false", "joints.motors.time_constant=0.0",
]


def paper_plant(*overrides):
    return without_thruster_lag(make_scenario(*NOT_THE_PLANT, *overrides, quiet=False))


def _model(scenario, factor=1.0, factors=None):
    """The planar nominal model of the scenario's plant (the fast path's parameters, read
    from the model file and the water bodies), every dynamic parameter scaled by factor."""
    sp = scenario_plant(scenario)
    fast = fast_path_parameters(sp.plant, sp.layout.base, sp.bodies, scenario.joints.friction, sp.layout.motor_joints,
                                "controller.task_model")
    return NominalModel.from_plant(fast.params, fast.drag, fast.added_mass, fast.friction, factor, factors)


@pytest.mark.parametrize("water", ["planar_fast", "separate"])
def test_nominal_model_with_no_uncertainty_is_the_plant(rng, water):
    """Same acceleration as the simulated plant (drag, added mass, friction) at random states,
    with the simulation's water the planar fast path or the general systems."""
    for _ in range(5):
        q = rng.uniform(-1, 1, 5)
        v = rng.uniform(-0.5, 0.5, 5)
        torques = rng.uniform(-2, 2, 2)
        c, s = np.cos(q[2]), np.sin(q[2])
        twist_B = [float(c * v[0] + s * v[1]), float(-s * v[0] + c * v[1]), 0.0, 0.0, 0.0, float(v[2])]
        scenario = paper_plant(
            f"water.implementation={water}", "initial.p_WT=[]", f"initial.p_WBo=[{q[0]}, {q[1]}, 0.0]",
            f"initial.rpy_WB=[0.0, 0.0, {q[2]}]", f"initial.twist_B={twist_B}", f"initial.joint_positions={q[3:].tolist()}",
            f"initial.joint_velocities={v[3:].tolist()}", f"open_loop.joint_torques={torques.tolist()}",
        )
        sim = build_simulation(scenario)
        sim.simulator.Initialize()
        plant = sim.plant
        plant_context = plant.GetMyContextFromRoot(sim.simulator.get_context())
        q0, v0 = plant.GetPositions(plant_context), plant.GetVelocities(plant_context)
        np.testing.assert_allclose(q0, q, atol=1e-12)
        np.testing.assert_allclose(v0, v, atol=1e-12)
        M, h = _model(scenario).dynamics(q0, v0)
        tau = np.r_[0, 0, 0, torques]
        np.testing.assert_allclose(np.linalg.solve(M, tau - h), plant_acceleration(sim), atol=1e-10)


def test_uncertainty_scales_the_model():
    scenario = paper_plant()
    exact, nominal = _model(scenario, 1.0), _model(scenario, 0.8)
    assert nominal.params.m == pytest.approx(0.8 * exact.params.m)
    assert nominal.params.L1 == exact.params.L1  # lengths are known
    assert nominal.drag.Xuu == pytest.approx(0.8 * exact.drag.Xuu)
    assert nominal.hull_added[1] == pytest.approx(0.8 * 80.0)
    one = _model(scenario, 1.0, {"m": 0.5})
    assert one.params.m == pytest.approx(62.5) and one.params.m1 == 5.0
    with pytest.raises(ValueError, match="unknown uncertain parameter"):
        _model(scenario, 1.0, {"mass": 1})


def test_task_dynamics_and_null_space_invisibility(rng):
    """With tau = J' F + N' tau_0, the model's mu'' solves Lambda mu'' + eta = F for any tau_0."""
    model = _model(paper_plant())
    for _ in range(10):
        q, v = rng.uniform(-1, 1, 5), rng.uniform(-0.3, 0.3, 5)
        kp, kd = rng.uniform(0, 3, 3), rng.uniform(0, 3, 3)
        terms = task_terms(model, q, v, rng.uniform(-1, 1, 3), kp, kd)
        # The planar kinematics with its default (Appendix A) lengths, which the URDF's are.
        np.testing.assert_allclose(terms.mu, forward_kinematics(q), atol=1e-12)
        np.testing.assert_allclose(terms.J, jacobian(q), atol=1e-12)
        F = rng.uniform(-5, 5, 2)
        M, h = model.dynamics(q, v)
        vdot = np.linalg.solve(M, terms.J.T @ F + terms.tau_null - h)
        mu_ddot = terms.J @ vdot + jacobian_dot_times_v(q, v)
        np.testing.assert_allclose(terms.Lambda @ mu_ddot + terms.eta, F, atol=1e-9)


def _fix(system, values):
    context = system.CreateDefaultContext()
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, np.asarray(value, dtype=float))
    return context


def test_control_laws_against_hand_values():
    Kc, Lam = np.array([5.0, 4.0]), np.array([3.0, 2.0])
    inputs = {
        "mu_desired": [1.0, 2.0, 0.1, -0.2, 0.01, 0.02], "mu": [0.99, 2.01], "mu_dot": [0.12, -0.18],
        "feedback": [0.05, -0.03], "tau_dis_hat": [1.5, -0.5], "task_inertia": [3.0, 0.5, 0.5, 2.0],
        "task_bias": [0.7, -0.2],
    }
    e, de = np.array([0.01, -0.01]), np.array([-0.02, -0.02])
    mu_r = np.array([0.01, 0.02]) + 2 * Lam * de + Lam**2 * e
    M = np.array([[3.0, 0.5], [0.5, 2.0]])
    expected = {
        "proposed": M @ (mu_r + Kc * np.array([0.05, -0.03])) - [1.5, -0.5] + [0.7, -0.2],
        "l-pid": np.array([0.05, -0.03]) - [1.5, -0.5],
    }
    for law, value in expected.items():
        block = TaskSpaceControlLaw(law, Kc, Lam)
        out = block.GetOutputPort("tau_ct").Eval(_fix(block, inputs))
        np.testing.assert_allclose(out, value, atol=1e-12)


def test_disturbance_estimator_step_against_hand_values():
    cfg = DisturbanceEstimatorConfig(s_coupling=0.5)
    h, Gamma, ups0 = 0.01, np.array([2.0, 3.0]), np.array([0.4, -0.1])
    block = DisturbanceEstimator(cfg, Gamma, h, ups0)
    inputs = {"tau_ct": [1.0, -2.0], "mu_dot": [0.1, 0.2], "feedback": [0.05, 0.01],
              "task_inertia": [3.0, 0.5, 0.5, 2.0], "task_bias": [0.3, 0.1]}
    context = _fix(block, inputs)
    np.testing.assert_allclose(block.GetOutputPort("tau_dis_hat").Eval(context), ups0 + Gamma * [0.1, 0.2])
    M = np.array([[3.0, 0.5], [0.5, 2.0]])
    # eq. 22: Upsilon' = -Gamma M^-1 w - kappa M^-1 S, w = tau_ct + Upsilon + Gamma mu' - eta
    # (Gamma M^-1, not M^-1 Gamma: they differ for these unequal per-axis gains)
    w = np.array([1.0, -2.0]) + ups0 + Gamma * [0.1, 0.2] - [0.3, 0.1]
    rate = Gamma * np.linalg.solve(M, w) + 0.5 * np.linalg.solve(M, [0.05, 0.01])
    updated = block.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(updated, ups0 - h * rate, atol=1e-14)


def test_fuzzy_pid_output_and_integral_against_hand_values():
    cfg = FuzzyPIDConfig(Ke=[10.0, 5.0], Kd=[2.0, 1.0], K1=[0.3, 0.2], K2=[0.9, 0.7], integral_limit=0.02)
    block = FuzzyPID(cfg, 0.01)
    context = _fix(block, {"mu_desired": [1.0, 1.0, 0.1, 0.0, 0, 0], "mu": [0.97, 1.05], "mu_dot": [0.05, 0.1]})
    context.SetDiscreteState(np.array([0.01, -0.019]))
    u = [infer_scalar(10 * 0.03, 2 * 0.05), infer_scalar(5 * -0.05, 1 * -0.1)]
    np.testing.assert_allclose(block.GetOutputPort("S_PID").Eval(context),
                               [0.3 * u[0] + 0.9 * 0.01, 0.2 * u[1] + 0.7 * -0.019], atol=1e-14)
    updated = block.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(updated, [0.01 + 0.01 * u[0], max(-0.019 + 0.01 * u[1], -0.02)], atol=1e-14)
    assert updated[1] == -0.02  # anti-windup clipped it


def test_redundancy_resolution_splits_and_rotates():
    block = RedundancyResolution()
    J = np.arange(10.0).reshape(2, 5) / 10
    context = _fix(block, {"tau_ct": [2.0, -1.0], "jacobian": J.ravel(), "null_space_force": [0.1, 0.2, 0.3, 0.4, 0.5],
                           "q_measured": [0, 0, 0.5, 0, 0]})
    tau = J.T @ [2.0, -1.0] + [0.1, 0.2, 0.3, 0.4, 0.5]
    c, s = np.cos(0.5), np.sin(0.5)
    np.testing.assert_allclose(block.GetOutputPort("body_wrench_B").Eval(context),
                               [c * tau[0] + s * tau[1], -s * tau[0] + c * tau[1], tau[2]], atol=1e-14)
    np.testing.assert_allclose(block.GetOutputPort("joint_torques").Eval(context), tau[3:], atol=1e-14)


# The paper's ideal condition (section 4.3's tuning): no current, no disturbance, no noise, no
# actuator or sensor lag, as the shipped ideal.yaml; and here an exact model (uncertainty 1).
IDEAL = [*NOT_THE_PLANT, "controller.uncertainty=1.0"]


def ideal(*overrides):
    return paper_plant(*IDEAL, *overrides)


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_every_controller_meets_the_tuning_criterion_in_ideal_conditions(law):
    """Paper, section 4.3: tuned for max error below 1 cm after the first 5 s, ideal conditions.
    (The fused controller, bit-identical to the blocks (test_fused_controller.py), for speed.)"""
    scenario = ideal("controller.implementation=fused")
    assert scenario.duration == 180.0
    _, series = run(scenario, scenario.duration, law)
    metrics = tracking_metrics(series, after=5.0)
    assert metrics["x"]["max_error"] < 0.01 and metrics["y"]["max_error"] < 0.01, metrics


def test_estimator_converges_to_an_end_effector_force_at_the_predicted_rate():
    f = np.array([3.0, -2.0])
    # A constant world force on link2 at the end effector (the tool frame's origin on link2).
    plant = scenario_plant(paper_plant()).plant
    p_BoQ_B = plant.GetFrameByName("end_effector").GetFixedPoseInBodyFrame().translation().tolist()
    assert plant.GetFrameByName("end_effector").body().name() == "link2"
    scenario = ideal(
        f"disturbances=[!Wrench {{body: link2, p_BoQ_B: {p_BoQ_B}, frame: world, wrench: [{f[0]}, {f[1]}, 0, 0, 0, 0]}}]",
        "controller.estimator.s_coupling=0.0", "duration=12",
    )
    sim, series = run(scenario, scenario.duration, "proposed")
    estimate = series["tau_dis_hat"]
    # Prediction: tau^' = Gamma Lambda^-1 (f - tau^), Lambda along the logged motion.
    model = sim.control.model
    assert isinstance(model, NominalModel)
    gamma = np.asarray(scenario.controller.Gamma)
    predicted = [estimate[1]]
    for k in range(1, len(series["t"]) - 1):
        terms = task_terms(model, series["q"][k], series["v"][k], [0, 0, 0], [0, 0, 0], [0, 0, 0])
        predicted.append(predicted[-1] + 0.01 * gamma * np.linalg.solve(terms.Lambda, f - predicted[-1]))
    predicted = np.array(predicted)
    gap0 = np.linalg.norm(f - estimate[1])
    assert np.max(np.linalg.norm(estimate[1:] - predicted, axis=1)) < 0.05 * gap0
    assert np.linalg.norm(f - estimate[-1]) < 0.02 * gap0  # converged


# The paper run end to end (the whole 180 s, every effect on, each law, held to the paper's
# 1 cm after 5 s): tests/test_planar_general_controller.py::test_paper_scenario_end_to_end,
# on the 180 s runs it compares the two task models with (one set of runs for both checks).
