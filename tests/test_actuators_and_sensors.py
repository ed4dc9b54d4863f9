"""Thrusters, allocation, joint motors, friction and sensors against analytic responses."""

import copy
import dataclasses as dc
import math

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from auvms_drake.physics.joint_friction import JointFriction
from auvms_drake.physics.sensors import StateSensors
from auvms_drake.physics.thruster_layout import allocate, allocation_pseudo_inverse, wrench_axis_indices
from auvms_drake.physics.thruster_layout import allocation_matrix as general_allocation_matrix
from auvms_drake.physics.thrusters import Thrusters
from auvms_drake.planar.forces import ThrustGeneralizedForce
from auvms_drake.scenario import load_scenario, validate
from auvms_drake.simulation.plant_model import add_model, scenario_plant
from auvms_drake.simulation.station import thruster_units
from conftest import make_scenario, run

PAPER = load_scenario("paper")
UNITS = thruster_units(PAPER)  # the paper's four hull thrusters (physics.thruster_layout.Thruster)
MAX_THRUST = 100.0  # each thruster's limit, forward and reverse alike
PLANAR_AXES = ("X", "Y", "N")  # the wrench a planar base commands
# The paper's sensor noise per channel, q = [x, y, psi, th1, th2] and their rates: 1 mm,
# 1 mrad heading, 0.1 mrad encoders; 2 mm/s, 2 mrad/s, 1 mrad/s.
PAPER_SIGMA = np.array([1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 2e-3, 2e-3, 2e-3, 1e-3, 1e-3])


def allocation_matrix(units):
    """The planar B (3 x n) written out here from each thruster's point [x, y]_B and its axis
    in the hull's plane [cos a, sin a]: column [cos a, sin a, x sin a - y cos a]
    (docs/modeling.md, section 6)."""
    cols = []
    for unit in units:
        x, y, z = unit.p_BoT_B
        c, s, axis_z = np.asarray(unit.axis_B, dtype=float) / np.linalg.norm(unit.axis_B)
        assert z == 0.0 and axis_z == 0.0  # in the hull's plane
        cols.append([c, s, x * s - y * c])
    return np.array(cols).T


def _allocate(units, wrench, max_thrust):
    """The general allocation (physics/thruster_layout.py) on the planar hull's thrusters,
    for a wrench [X, Y, N]: the X, Y, N columns of pinv(B) of the general 6 x 4 matrix."""
    B_pinv = allocation_pseudo_inverse(general_allocation_matrix(units))[:, wrench_axis_indices(PLANAR_AXES)]
    return allocate(B_pinv, wrench, [max_thrust] * len(units), [max_thrust] * len(units))


def test_the_papers_thrusters():
    assert [u.name for u in UNITS] == ["t1", "t2", "t3", "t4"]
    assert all(u.body == "hull" and u.max_forward == u.max_reverse == MAX_THRUST for u in UNITS)
    assert scenario_plant(PAPER).layout.base.wrench_axes == PLANAR_AXES


def test_thruster_step_response_is_first_order():
    T = 0.25
    scenario = make_scenario("open_loop.wrench_B=[40, 0, 0, 0, 0, 0]", "duration=2")
    for unit in scenario.thrusters.units:
        unit.time_constant = T
    validate(scenario)
    _, series = run(scenario)
    t = series["t"]
    expected = 20.0 * (1.0 - np.exp(-t / T))  # each stern thruster carries half the surge
    np.testing.assert_allclose(series["thrust"][:, 0], expected, atol=2e-4 * 20)
    np.testing.assert_allclose(series["thrust"][:, 1], expected, atol=2e-4 * 20)
    np.testing.assert_allclose(series["thrust"][:, 2:], 0.0, atol=1e-9)


def test_joint_motor_step_response_is_first_order():
    T = 0.05
    scenario = make_scenario(f"joints.motors.time_constant={T}", "open_loop.joint_torques=[2.0, -1.0]", "duration=0.5")
    sim, _ = run(scenario)
    motors = sim.station.motors
    torque = motors.GetOutputPort("torque").Eval(motors.GetMyContextFromRoot(sim.simulator.get_context()))
    np.testing.assert_allclose(torque, np.array([2.0, -1.0]) * (1 - math.exp(-0.5 / T)), rtol=1e-4)


def test_planar_thrusters_are_general_thrusters_in_the_hull_plane():
    """The scenario's poses give the planar matrix as rows X, Y, N of the general one, and
    nothing on Z, K, M (the thrusters lie in the hull's plane); the fast path's B is those rows."""
    B6 = general_allocation_matrix(UNITS)
    np.testing.assert_allclose(B6[[0, 1, 5]], allocation_matrix(UNITS), atol=1e-15)
    np.testing.assert_array_equal(B6[[2, 3, 4]], 0.0)
    assert wrench_axis_indices(PLANAR_AXES) == [0, 1, 5]


def test_thrust_enters_as_the_body_wrench_rotated_by_the_heading(rng):
    """Generalized force of the thrusts: [R(psi) (B f)_xy, (B f)_N, 0, 0] for any state."""
    B = allocation_matrix(UNITS)
    block = ThrustGeneralizedForce(general_allocation_matrix(UNITS)[wrench_axis_indices(PLANAR_AXES)])  # as the station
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

    from auvms_drake.physics.thrusters import propeller_infos

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    add_model(plant, PAPER.model)
    plant.Finalize()
    propellers = builder.AddSystem(Propeller(propeller_infos(plant, UNITS)))
    builder.Connect(plant.get_body_poses_output_port(), propellers.get_body_poses_input_port())
    builder.ExportInput(propellers.get_command_input_port(), "thrust")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    planar = ThrustGeneralizedForce(general_allocation_matrix(UNITS)[wrench_axis_indices(PLANAR_AXES)])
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
    B = allocation_matrix(UNITS)
    assert np.linalg.matrix_rank(B) == 3
    for _ in range(200):
        wrench = rng.uniform(-1, 1, 3) * [50, 50, 10]
        f, scale = _allocate(UNITS, wrench, 1e9)
        np.testing.assert_allclose(B @ f, wrench, atol=1e-10)
        assert scale == 1.0


def test_saturation_keeps_wrench_direction(rng):
    B = allocation_matrix(UNITS)
    for _ in range(200):
        wrench = rng.uniform(-1, 1, 3) * [1000, 1000, 300]
        f, scale = _allocate(UNITS, wrench, MAX_THRUST)
        assert np.max(np.abs(f)) <= MAX_THRUST + 1e-9
        achieved = B @ f
        if scale < 1.0:
            assert np.max(np.abs(f)) == pytest.approx(MAX_THRUST)
        np.testing.assert_allclose(achieved, scale * wrench, atol=1e-9)  # same direction, shorter
        assert achieved @ wrench > 0


def _expected_saturation(B_pinv, wrench, max_forward, max_reverse):
    """(scale, binding thruster, its side) written out here: the unscaled thrusts pinv(B) w,
    each measured against the limit of the side it pushes on (forward for f > 0, reverse for
    f < 0); the smallest ratio binds."""
    f0 = B_pinv @ wrench
    with np.errstate(divide="ignore"):
        ratio = np.where(f0 > 0, max_forward / f0, np.where(f0 < 0, max_reverse / -f0, np.inf))
    i = int(np.argmin(ratio))
    return min(1.0, float(ratio[i])), i, "forward" if f0[i] > 0 else "reverse"


def _unequal_limit_units(case):
    """(thrusters without lag, the wrench axes they are commanded on, a wrench scale that saturates)."""
    if case == "bluerov2":
        units = thruster_units(load_scenario("bluerov2_heavy_alpha"))
        assert all((u.max_forward, u.max_reverse) == (51.44, 39.91) for u in units)  # T200 at 16 V
        axes, scale = ("X", "Y", "Z", "K", "M", "N"), np.array([150.0, 150.0, 150.0, 15.0, 15.0, 15.0])
    else:  # the paper's hull layout with a weaker reverse
        units = [dc.replace(u, max_forward=100.0, max_reverse=60.0) for u in UNITS]
        axes, scale = PLANAR_AXES, np.array([300.0, 300.0, 60.0])
    return [dc.replace(u, time_constant=0.0) for u in units], axes, scale


@pytest.mark.parametrize("case", ["bluerov2", "planar_hull"])
def test_wrench_command_saturates_each_thruster_at_the_limit_of_its_own_side(case, rng):
    """The general thruster block (physics/thrusters.Thrusters, wrench command) with unequal
    forward and reverse limits, driven into saturation: every thruster within
    [-max_reverse, +max_forward]; the binding thruster exactly at the limit of the side it
    saturates on (forward and reverse both occur); the delivered wrench s w along the request.
    A block that took the reverse limit for both sides stops a forward-binding thruster at
    max_reverse and scales by max_reverse / f: both checks fail."""
    units, axes, scale = _unequal_limit_units(case)
    rows = wrench_axis_indices(axes)
    B = general_allocation_matrix(units)[rows]
    B_pinv = np.linalg.pinv(B)
    assert np.linalg.matrix_rank(B) == len(rows)  # every requested wrench is reachable
    fwd = np.array([u.max_forward for u in units])
    rev = np.array([u.max_reverse for u in units])
    block = Thrusters(None, units, command="wrench", wrench_axes=None if len(rows) == 6 else axes, propellers=False)
    context = block.CreateDefaultContext()
    sides = {"forward": 0, "reverse": 0}
    beyond_reverse_limit = 0  # forward thrusts above max_reverse: where the unequal limits matter
    for _ in range(300):
        wrench = rng.normal(size=len(rows)) * scale
        block.GetInputPort("wrench_B").FixValue(context, wrench)
        f = block.GetOutputPort("thrust_command_saturated").Eval(context)
        s = block.GetOutputPort("saturation_scale").Eval(context)[0]
        np.testing.assert_array_equal(block.GetOutputPort("thrust").Eval(context), f)  # no lag: delivered = commanded
        assert np.all(f <= fwd + 1e-12) and np.all(f >= -rev - 1e-12)
        expected_s, i, side = _expected_saturation(B_pinv, wrench, fwd, rev)
        if expected_s == 1.0:
            continue
        assert s == pytest.approx(expected_s, rel=1e-12)
        assert f[i] == pytest.approx(fwd[i] if side == "forward" else -rev[i], abs=1e-12)
        sides[side] += 1
        beyond_reverse_limit += int(np.any(f > rev + 1e-9))
        achieved = B @ f
        np.testing.assert_allclose(achieved, s * wrench, atol=1e-9 * np.linalg.norm(wrench))  # same direction, shorter
        assert achieved @ wrench > 0
    assert sides["forward"] > 30 and sides["reverse"] > 30, sides
    assert beyond_reverse_limit > 30


def test_unequal_thrust_limits_in_a_bluerov2_run():
    """Through the pipeline (the BlueROV2 scenario, open loop): a wrench and its opposite,
    both beyond the thrusters. The same binding thruster saturates forward at +51.44 N for
    one and in reverse at -39.91 N for the other, so the two scales differ (equal limits
    would give one scale); the logged commands stay within the limits and deliver s w."""
    wrench = np.array([400.0, -150.0, 250.0, 10.0, -20.0, 30.0])
    units = thruster_units(load_scenario("bluerov2_heavy_alpha"))
    B = general_allocation_matrix(units)
    fwd = np.array([u.max_forward for u in units])
    rev = np.array([u.max_reverse for u in units])
    scales, binding = [], []
    for sign in (1.0, -1.0):
        w = sign * wrench
        scenario = make_scenario(f"open_loop.wrench_B={w.tolist()}", "duration=0.3", "disturbances=[]",
                                 "water.implementation=fused", quiet=False, name="bluerov2_heavy_alpha")
        _, series = run(scenario)
        np.testing.assert_array_equal(series["thrust_max_forward"], fwd)
        np.testing.assert_array_equal(series["thrust_max_reverse"], rev)
        expected_s, i, side = _expected_saturation(np.linalg.pinv(B), w, fwd, rev)
        assert side == ("forward" if sign > 0 else "reverse") and expected_s < 1.0
        for f, s in zip(series["thrust_command"], series["saturation_scale"]):
            assert s == pytest.approx(expected_s, rel=1e-12)
            assert f[i] == pytest.approx(fwd[i] if sign > 0 else -rev[i], abs=1e-12)
            np.testing.assert_allclose(B @ f, s * w, atol=1e-9)
        thrust = series["thrust"]  # through the 0.1 s lag: within the limits too
        assert np.all(thrust <= fwd + 1e-12) and np.all(thrust >= -rev - 1e-12)
        scales.append(expected_s)
        binding.append(i)
    assert binding[0] == binding[1]
    assert scales[1] == pytest.approx(scales[0] * rev[i] / fwd[i], rel=1e-12)


def test_pseudo_inverse_without_the_rows_no_thruster_acts_on(rng):
    """pinv of B with zero rows: the pinv of the acting rows, exact zero columns elsewhere,
    and still numpy's pinv of the whole matrix to rounding."""
    B6 = general_allocation_matrix(UNITS)
    P = allocation_pseudo_inverse(B6)
    np.testing.assert_array_equal(P[:, [0, 1, 5]], np.linalg.pinv(allocation_matrix(UNITS)))
    np.testing.assert_array_equal(P[:, [2, 3, 4]], 0.0)
    np.testing.assert_allclose(P, np.linalg.pinv(B6), atol=1e-14)
    full = rng.normal(size=(6, 8))  # no zero row: numpy's pinv unchanged
    np.testing.assert_array_equal(allocation_pseudo_inverse(full), np.linalg.pinv(full))


def test_saturation_is_reported_in_a_run():
    scenario = make_scenario("open_loop.wrench_B=[500, 0, 0, 0, 0, 0]", "duration=0.1")
    _, series = run(scenario)
    assert np.all(series["saturation_scale"] == pytest.approx(100.0 / 250.0))
    assert np.max(np.abs(series["thrust"])) == pytest.approx(100.0)


def _planar_plant():
    plant = MultibodyPlant(0.0)
    add_model(plant, PAPER.model)
    plant.Finalize()
    return plant


def _eval_friction(cfg, w):
    block = JointFriction(_planar_plant(), ["th1", "th2"], cfg["coulomb"], cfg["viscous"], cfg["smoothing_velocity"])
    context = block.CreateDefaultContext()
    # Distinct non-zero entries elsewhere: reading the wrong state entry changes the torque.
    block.GetInputPort("state").FixValue(context, np.r_[0.37 * np.arange(1, 9), w])
    return block.GetOutputPort("generalized_force").Eval(context)


def test_friction_opposes_motion_with_configured_magnitude():
    cfg = dict(coulomb=[0.3, 0.1], viscous=[0.2, 0.05], smoothing_velocity=0.01)
    coulomb, viscous = cfg["coulomb"], cfg["viscous"]
    for w in ([0.5, -2.0], [-1.0, 0.3]):
        tau = _eval_friction(cfg, w)
        np.testing.assert_allclose(tau[:3], 0.0)
        for i in range(2):
            expected = -(coulomb[i] * math.tanh(w[i] / 0.01) + viscous[i] * w[i])
            assert tau[3 + i] == pytest.approx(expected, rel=1e-12)
            assert tau[3 + i] * w[i] < 0
            # Well above the smoothing velocity the Coulomb part has its full size.
            assert abs(tau[3 + i]) == pytest.approx(coulomb[i] + viscous[i] * abs(w[i]), rel=1e-6)
    np.testing.assert_allclose(_eval_friction(cfg, [0.0, 0.0]), 0.0)


def _paper_sensors(**changes):
    """The paper scenario's sensor configuration with some fields changed."""
    cfg = copy.deepcopy(PAPER.sensors)
    for key, value in changes.items():
        setattr(cfg, key, value)
    return cfg


def _sensors(cfg):
    """The general sensor block on the planar plant, as the station adds it (its base joints
    x, y, psi: the heading is an attitude channel)."""
    built = scenario_plant(PAPER)
    return StateSensors(built.plant, cfg, built.layout.base.joints)


def _sensor_run(cfg, x_true, duration, initial=None, seed=0):
    from pydrake.common import RandomGenerator

    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(np.asarray(x_true, dtype=float)))
    sensors = builder.AddSystem(_sensors(cfg))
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
    cfg = _paper_sensors(dynamics_enabled=False)
    sensors = _sensors(cfg)
    sigma = np.r_[sensors.sigma_q, sensors.sigma_v]
    np.testing.assert_array_equal(sigma, PAPER_SIGMA)  # the levels by channel kind are the paper's per channel
    x_true = np.arange(10) * 0.1
    _, z = _sensor_run(cfg, x_true, 100.0)
    noise = z - x_true
    n = len(noise)
    assert n > 9000
    assert np.all(np.abs(noise.mean(axis=0)) < 5 * sigma / math.sqrt(n))
    np.testing.assert_allclose(noise.std(axis=0), sigma, rtol=5 * math.sqrt(1 / (2 * n)))
    # Channels are independent.
    corr = np.corrcoef(noise.T)
    assert np.max(np.abs(corr - np.eye(10))) < 5 / math.sqrt(n)


def test_sensor_lag_is_first_order():
    cfg = _paper_sensors(noise_enabled=False, time_constants_q=[0.01, 0.02, 0.05, 0.1, 0.2])
    t, z = _sensor_run(cfg, np.ones(10), 0.5)
    tau = np.array(cfg.time_constants_q + [cfg.time_constant_v] * 5)
    np.testing.assert_allclose(z, 1 - np.exp(-t[:, None] / tau), atol=1e-4)


def test_same_seed_same_run_other_seed_other_run():
    base = ["sensors.noise_enabled=true", "sensors.dynamics_enabled=true",
            "current=!GaussMarkovCurrent {time_constant: 5.0}", "duration=3"]

    def with_drag(scenario):  # the paper's damping, no added mass
        scenario.water.bodies = copy.deepcopy(PAPER.water.bodies)
        for body in scenario.water.bodies:
            body.added_mass = [0.0] * 6
        validate(scenario)
        return scenario

    _, a = run(with_drag(make_scenario(*base, "seed=7")))
    _, b = run(with_drag(make_scenario(*base, "seed=7")))
    _, c = run(with_drag(make_scenario(*base, "seed=8")))
    for key in ("q", "q_measured", "v_measured", "current"):
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["q_measured"], c["q_measured"])
    assert not np.array_equal(a["current"], c["current"])


def test_planar_sensors_draw_the_noise_of_one_ten_wide_random_source():
    """The general sensor block on the planar plant gives, bit for bit, the measurement of
    the planar block of release 0.1, written out here: one RandomSource of 10 standard
    normals per sample, scaled by [sigma_q; sigma_v] and added to the lagged state."""
    from pydrake.common import RandomDistribution, RandomGenerator
    from pydrake.systems.primitives import Adder, FirstOrderLowPassFilter, Gain, RandomSource

    cfg = _paper_sensors(time_constants_q=[0.01, 0.02, 0.03, 0.04, 0.05])
    x_true = np.linspace(-1.0, 1.0, 10)
    t, z = _sensor_run(cfg, x_true, 0.5, seed=11)
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(x_true))
    lag = builder.AddSystem(FirstOrderLowPassFilter(np.array(cfg.time_constants_q + [cfg.time_constant_v] * 5)))
    noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, 10, cfg.sample_period))
    scale = builder.AddSystem(Gain(PAPER_SIGMA))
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
