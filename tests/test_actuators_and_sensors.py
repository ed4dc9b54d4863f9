"""Thrusters, allocation, joint motors, friction and sensors against analytic responses."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from auvms_drake.planar.joint_friction import JointFriction
from auvms_drake.planar.plant import add_auvms_plant
from auvms_drake.planar.sensors import Sensors
from auvms_drake.planar.thrusters import planar_allocation_matrix, planar_thrusters
from auvms_drake.scenario import JointFrictionConfig, SensorConfig, ThrusterConfig
from auvms_drake.physics.thruster_layout import allocate, allocation_pseudo_inverse
from auvms_drake.physics.thruster_layout import allocation_matrix as general_allocation_matrix
from conftest import make_scenario, run


def allocation_matrix(units):
    """The planar B (3 x n) written out here from the scenario's [x, y]_B and angle: column
    [cos a, sin a, x sin a - y cos a] (docs/modeling.md, section 6)."""
    cols = []
    for unit in units:
        x, y = unit.position_B
        a = math.radians(unit.direction_deg)
        cols.append([math.cos(a), math.sin(a), x * math.sin(a) - y * math.cos(a)])
    return np.array(cols).T


def _allocate(cfg, wrench, max_thrust):
    """The general allocation (vehicle/thruster_layout.py) on the planar hull's thrusters,
    for a wrench [X, Y, N]: the X, Y, N columns of pinv(B) of the general 6 x 4 matrix."""
    B_pinv = allocation_pseudo_inverse(general_allocation_matrix(planar_thrusters(cfg)))[:, [0, 1, 5]]
    return allocate(B_pinv, wrench, [max_thrust] * len(cfg.units), [max_thrust] * len(cfg.units))


def test_thruster_step_response_is_first_order():
    T = 0.25
    scenario = make_scenario(f"thrusters.time_constant={T}", "open_loop.body_wrench_B=[40, 0, 0]", "duration=2")
    _, series = run(scenario)
    t = series["t"]
    expected = 20.0 * (1.0 - np.exp(-t / T))  # each stern thruster carries half the surge
    np.testing.assert_allclose(series["thrust"][:, 0], expected, atol=2e-4 * 20)
    np.testing.assert_allclose(series["thrust"][:, 1], expected, atol=2e-4 * 20)
    np.testing.assert_allclose(series["thrust"][:, 2:], 0.0, atol=1e-9)


def test_joint_motor_step_response_is_first_order():
    T = 0.05
    scenario = make_scenario(f"joint_motors.time_constant={T}", "open_loop.joint_torques=[2.0, -1.0]", "duration=0.5")
    sim, _ = run(scenario)
    torque = sim.handles.joint_motors.GetOutputPort("torque").Eval(
        sim.handles.joint_motors.GetMyContextFromRoot(sim.simulator.get_context()))
    np.testing.assert_allclose(torque, np.array([2.0, -1.0]) * (1 - math.exp(-0.5 / T)), rtol=1e-4)


def test_planar_thrusters_are_general_thrusters_in_the_hull_plane():
    """The adapter's poses give the planar matrix as rows X, Y, N of the general one, and
    nothing on Z, K, M (the thrusters lie in the hull's plane)."""
    cfg = ThrusterConfig()
    B6 = general_allocation_matrix(planar_thrusters(cfg))
    np.testing.assert_allclose(B6[[0, 1, 5]], allocation_matrix(cfg.units), atol=1e-15)
    np.testing.assert_array_equal(B6[[2, 3, 4]], 0.0)
    np.testing.assert_array_equal(planar_allocation_matrix(cfg), B6[[0, 1, 5]])


def test_thrust_enters_as_the_body_wrench_rotated_by_the_heading(rng):
    """Generalized force of the thrusts: [R(psi) (B f)_xy, (B f)_N, 0, 0] for any state."""
    from auvms_drake.planar.thrusters import ThrustGeneralizedForce

    cfg = ThrusterConfig()
    B = allocation_matrix(cfg.units)
    block = ThrustGeneralizedForce(cfg)
    context = block.CreateDefaultContext()
    for psi in (0.0, 0.6, 2.0, -2.5):
        f = rng.uniform(-50, 50, 4)
        state = rng.uniform(-1, 1, 10)
        state[2] = psi
        block.GetInputPort("state").FixValue(context, state)
        block.GetInputPort("thrust").FixValue(context, f)
        X, Y, N = B @ f
        c, s = math.cos(psi), math.sin(psi)
        expected = [c * X - s * Y, s * X + c * Y, N, 0.0, 0.0]
        np.testing.assert_allclose(block.GetOutputPort("generalized_force").Eval(context), expected, atol=1e-12)


def test_planar_thrust_map_equals_drakes_propeller_through_the_plant_jacobian(rng):
    """The planar fast path against the general one: Drake's Propeller applies each thrust
    as a spatial force at its pose on the hull; the plant maps the forces to generalized
    forces (MultibodyPlant.CalcGeneralizedForces, J^T F). Same numbers for any state."""
    from pydrake.multibody.plant import Propeller
    from pydrake.multibody.tree import MultibodyForces
    from pydrake.systems.framework import DiagramBuilder

    from auvms_drake.planar.thrusters import ThrustGeneralizedForce
    from auvms_drake.physics.thrusters import propeller_infos

    cfg = ThrusterConfig()
    builder = DiagramBuilder()
    plant, _ = add_auvms_plant(builder)
    propellers = builder.AddSystem(Propeller(propeller_infos(plant, planar_thrusters(cfg))))
    builder.Connect(plant.get_body_poses_output_port(), propellers.get_body_poses_input_port())
    builder.ExportInput(propellers.get_command_input_port(), "thrust")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    planar = ThrustGeneralizedForce(cfg)
    planar_context = planar.CreateDefaultContext()
    for _ in range(6):
        x = rng.uniform(-2, 2, 10)
        f = rng.uniform(-100, 100, 4)
        plant.SetPositionsAndVelocities(plant_context, x)
        diagram.GetInputPort("thrust").FixValue(context, f)
        forces = MultibodyForces(plant)
        for applied in propellers.get_spatial_forces_output_port().Eval(propellers.GetMyContextFromRoot(context)):
            body = plant.get_body(applied.body_index)
            p_BoBq_W = body.EvalPoseInWorld(plant_context).rotation() @ applied.p_BoBq_B
            body.AddInForce(plant_context, p_BoBq_W, applied.F_Bq_W, plant.world_frame(), forces)
        tau_general = plant.CalcGeneralizedForces(plant_context, forces)
        planar.GetInputPort("state").FixValue(planar_context, x)
        planar.GetInputPort("thrust").FixValue(planar_context, f)
        tau_planar = planar.GetOutputPort("generalized_force").Eval(planar_context)
        np.testing.assert_allclose(tau_planar, tau_general, atol=1e-11)
        assert np.max(np.abs(tau_general[:3])) > 1.0  # the comparison is not of zeros


def test_allocation_reproduces_every_feasible_wrench(rng):
    cfg = ThrusterConfig()
    B = allocation_matrix(cfg.units)
    assert np.linalg.matrix_rank(B) == 3
    for _ in range(200):
        wrench = rng.uniform(-1, 1, 3) * [50, 50, 10]
        f, scale = _allocate(cfg, wrench, 1e9)
        np.testing.assert_allclose(B @ f, wrench, atol=1e-10)
        assert scale == 1.0


def test_saturation_keeps_wrench_direction(rng):
    cfg = ThrusterConfig()
    B = allocation_matrix(cfg.units)
    for _ in range(200):
        wrench = rng.uniform(-1, 1, 3) * [1000, 1000, 300]
        f, scale = _allocate(cfg, wrench, cfg.max_thrust)
        assert np.max(np.abs(f)) <= cfg.max_thrust + 1e-9
        achieved = B @ f
        if scale < 1.0:
            assert np.max(np.abs(f)) == pytest.approx(cfg.max_thrust)
        np.testing.assert_allclose(achieved, scale * wrench, atol=1e-9)  # same direction, shorter
        assert achieved @ wrench > 0


def test_pseudo_inverse_without_the_rows_no_thruster_acts_on(rng):
    """pinv of B with zero rows: the pinv of the acting rows, exact zero columns elsewhere,
    and still numpy's pinv of the whole matrix to rounding."""
    cfg = ThrusterConfig()
    B6 = general_allocation_matrix(planar_thrusters(cfg))
    P = allocation_pseudo_inverse(B6)
    np.testing.assert_array_equal(P[:, [0, 1, 5]], np.linalg.pinv(allocation_matrix(cfg.units)))
    np.testing.assert_array_equal(P[:, [2, 3, 4]], 0.0)
    np.testing.assert_allclose(P, np.linalg.pinv(B6), atol=1e-14)
    full = rng.normal(size=(6, 8))  # no zero row: numpy's pinv unchanged
    np.testing.assert_array_equal(allocation_pseudo_inverse(full), np.linalg.pinv(full))


def test_saturation_is_reported_in_a_run():
    scenario = make_scenario("open_loop.body_wrench_B=[500, 0, 0]", "duration=0.1")
    _, series = run(scenario)
    assert np.all(series["saturation_scale"] == pytest.approx(100.0 / 250.0))
    assert np.max(np.abs(series["thrust"])) == pytest.approx(100.0)


def _eval_friction(cfg, w):
    block = JointFriction(cfg)
    context = block.CreateDefaultContext()
    # Distinct non-zero entries elsewhere: reading the wrong state entry changes the torque.
    block.GetInputPort("state").FixValue(context, np.r_[0.37 * np.arange(1, 9), w])
    return block.GetOutputPort("generalized_force").Eval(context)


def test_friction_opposes_motion_with_configured_magnitude():
    cfg = JointFrictionConfig(coulomb=[0.3, 0.1], viscous=[0.2, 0.05], smoothing_velocity=0.01)
    for w in ([0.5, -2.0], [-1.0, 0.3]):
        tau = _eval_friction(cfg, w)
        np.testing.assert_allclose(tau[:3], 0.0)
        for i in range(2):
            expected = -(cfg.coulomb[i] * math.tanh(w[i] / 0.01) + cfg.viscous[i] * w[i])
            assert tau[3 + i] == pytest.approx(expected, rel=1e-12)
            assert tau[3 + i] * w[i] < 0
            # Well above the smoothing velocity the Coulomb part has its full size.
            assert abs(tau[3 + i]) == pytest.approx(cfg.coulomb[i] + cfg.viscous[i] * abs(w[i]), rel=1e-6)
    np.testing.assert_allclose(_eval_friction(cfg, [0.0, 0.0]), 0.0)


def _planar_plant():
    builder = DiagramBuilder()
    plant, _ = add_auvms_plant(builder)
    return plant


def _sensor_run(cfg, x_true, duration, initial=None, seed=0):
    from pydrake.common import RandomGenerator

    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(np.asarray(x_true, dtype=float)))
    sensors = builder.AddSystem(Sensors(_planar_plant(), cfg))
    builder.Connect(source.get_output_port(), sensors.GetInputPort("state"))
    log_q = LogVectorOutput(sensors.GetOutputPort("q_measured"), builder, cfg.sample_period)
    log_v = LogVectorOutput(sensors.GetOutputPort("v_measured"), builder, cfg.sample_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(seed))
    simulator.AdvanceTo(duration)
    ctx = simulator.get_context()
    q = log_q.FindLog(ctx)
    return q.sample_times(), np.hstack([q.data().T, log_v.FindLog(ctx).data().T])


def test_sensor_noise_statistics_match_configuration():
    cfg = SensorConfig(dynamics_enabled=False)
    x_true = np.arange(10) * 0.1
    _, z = _sensor_run(cfg, x_true, 100.0)
    noise = z - x_true
    sigma = np.array(cfg.noise_std_q + cfg.noise_std_v)
    n = len(noise)
    assert n > 9000
    assert np.all(np.abs(noise.mean(axis=0)) < 5 * sigma / math.sqrt(n))
    np.testing.assert_allclose(noise.std(axis=0), sigma, rtol=5 * math.sqrt(1 / (2 * n)))
    # Channels are independent.
    corr = np.corrcoef(noise.T)
    assert np.max(np.abs(corr - np.eye(10))) < 5 / math.sqrt(n)


def test_sensor_lag_is_first_order():
    cfg = SensorConfig(noise_enabled=False, time_constant_q=[0.01, 0.02, 0.05, 0.1, 0.2])
    t, z = _sensor_run(cfg, np.ones(10), 0.5)
    tau = np.array(cfg.time_constant_q + cfg.time_constant_v)
    np.testing.assert_allclose(z, 1 - np.exp(-t[:, None] / tau), atol=1e-4)


def test_same_seed_same_run_other_seed_other_run():
    base = ["sensors.noise_enabled=true", "sensors.dynamics_enabled=true",
            "current=!GaussMarkovCurrent {time_constant: 5.0}", "drag.enabled=true", "duration=3"]
    _, a = run(make_scenario(*base, "seed=7"))
    _, b = run(make_scenario(*base, "seed=7"))
    _, c = run(make_scenario(*base, "seed=8"))
    for key in ("q", "q_measured", "v_measured", "current"):
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["q_measured"], c["q_measured"])
    assert not np.array_equal(a["current"], c["current"])


def test_planar_sensors_draw_the_noise_of_one_ten_wide_random_source():
    """The general sensor block on the planar plant gives, bit for bit, the measurement of
    the planar block it replaced, written out here: one RandomSource of 10 standard
    normals per sample, scaled by [sigma_q; sigma_v] and added to the lagged state."""
    from pydrake.common import RandomDistribution, RandomGenerator
    from pydrake.systems.primitives import Adder, FirstOrderLowPassFilter, Gain, RandomSource

    cfg = SensorConfig(time_constant_q=[0.01, 0.02, 0.03, 0.04, 0.05])
    x_true = np.linspace(-1.0, 1.0, 10)
    t, z = _sensor_run(cfg, x_true, 0.5, seed=11)
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(x_true))
    lag = builder.AddSystem(FirstOrderLowPassFilter(np.array(cfg.time_constant_q + cfg.time_constant_v)))
    noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, 10, cfg.sample_period))
    scale = builder.AddSystem(Gain(np.array(cfg.noise_std_q + cfg.noise_std_v)))
    add = builder.AddSystem(Adder(2, 10))
    builder.Connect(source.get_output_port(), lag.get_input_port())
    builder.Connect(noise.get_output_port(), scale.get_input_port())
    builder.Connect(lag.get_output_port(), add.get_input_port(0))
    builder.Connect(scale.get_output_port(), add.get_input_port(1))
    log = LogVectorOutput(add.get_output_port(), builder, cfg.sample_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(11))
    simulator.AdvanceTo(0.5)
    reference = log.FindLog(simulator.get_context())
    np.testing.assert_array_equal(reference.sample_times(), t)
    np.testing.assert_array_equal(reference.data().T, z)
    assert np.std(z[-10:] - x_true) > 1e-5  # noise is on
