"""3-D vehicle systems: thrusters from poses, current, disturbance, sensors, the BlueROV2 model.

Every expected value is analytic or written out from docs/vehicles/bluerov2_heavy_reach_alpha.md
("the doc"), never a number the code printed. Mutations each test was checked against are in
docs/vehicles.md ("Tests"). The model as it runs is the shipped scenario
auvms_drake/scenarios/bluerov2_heavy_alpha.yaml; auvms_drake/vehicles/bluerov2_heavy.py is the
cited record of its numbers, and the two are held equal here.
"""

import math
import time

import numpy as np
import pytest
from pydrake.common import RandomGenerator
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from auvms_drake.physics import attitude_noise
from auvms_drake.physics.current import GaussMarkovCurrent, OceanCurrent
from auvms_drake.physics.disturbance import BodyWrench, WorldWrench, constant_world_wrench
from auvms_drake.physics.joint_motors import JointMotors, joint_selection
from auvms_drake.physics.sensors import StateSensorConfig, StateSensors
from auvms_drake.physics.thruster_layout import allocate, allocation_matrix, allocation_pseudo_inverse, wrench_axis_indices
from auvms_drake.physics.thrusters import Thrusters
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.scenario.tree import Coefficients, Cylinder
from auvms_drake.simulation.plant_model import add_model
from auvms_drake.simulation.water_bodies import hydro_bodies, hydro_body
from auvms_drake.simulation.station import thruster_units
from auvms_drake.vehicles import bluerov2_heavy as rov
from auvms_drake.water.trim import level_trim
from conftest import run

H = 1.0 / math.sqrt(2.0)
FWD, REV = 51.44, 39.91  # doc section 6, T200 at 16 V

# The doc, section 5.3: the benchmark-convention allocation in FLU, written out (rows X Y Z K M N).
PUBLISHED_B_FLU = np.array([
    [0.7071, 0.7071, -0.7071, -0.7071, 0, 0, 0, 0],
    [0.7071, -0.7071, 0.7071, -0.7071, 0, 0, 0, 0],
    [0, 0, 0, 0, 1, 1, 1, 1],
    [0.0601, -0.0601, 0.0601, -0.0601, -0.218, 0.218, -0.218, 0.218],
    [-0.0601, -0.0601, 0.0601, 0.0601, -0.12, -0.12, 0.12, 0.12],
    [0.1888, -0.1888, -0.1888, 0.1888, 0, 0, 0, 0],
])


SCENARIO = "bluerov2_heavy_alpha"


def _add_model(plant):
    """The shipped scenario's model (the BlueROV2 Heavy + arm URDF) into `plant`."""
    return add_model(plant, load_scenario(SCENARIO).model)


@pytest.fixture(scope="module")
def plant():
    p = MultibodyPlant(0.0)
    _add_model(p)
    p.Finalize()
    return p


def _scenario_bodies(plant):
    """The shipped scenario's water bodies (what runs), without the trim float."""
    return hydro_bodies(plant, load_scenario(SCENARIO).water)


def default_positions(plant, arm_positions=rov.DEFAULT_ARM_POSITIONS, p_WBo=(0.0, 0.0, 0.0)):
    """q with the vehicle level at p_WBo and the arm joints (E, D, C, B) at `arm_positions`."""
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, plant.GetBodyByName(rov.VEHICLE_BODY), RigidTransform(np.asarray(p_WBo, dtype=float)))
    for name, angle in zip(rov.ARM_JOINTS, arm_positions):
        plant.GetJointByName(name).set_angle(context, float(angle))
    return plant.GetPositions(context)


def _budgeted_simulator(system, budget_s=60.0):
    """A Simulator of a block-level diagram whose AdvanceTo calls fail (RuntimeError naming the
    budget) once they have taken budget_s of wall clock in all, instead of hanging (the
    whole-run simulations use conftest.run)."""
    simulator = Simulator(system)
    deadline = time.perf_counter() + budget_s

    def monitor(context):
        if time.perf_counter() > deadline:
            return EventStatus.Failed(None, f"wall-clock budget of {budget_s:g} s exceeded at t = {context.get_time():g} s")
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    return simulator


def _rotated_vehicle_context(plant):
    ctx = plant.CreateDefaultContext()
    q = default_positions(plant, p_WBo=(1.0, -2.0, -5.0))
    plant.SetPositions(ctx, q)
    X_WB = RigidTransform(RollPitchYaw(0.4, -0.7, 2.1), [1.0, -2.0, -5.0])
    plant.SetFreeBodyPose(ctx, plant.GetBodyByName(rov.VEHICLE_BODY), X_WB)
    return ctx, X_WB


def _sum_about_point(plant, ctx, forces, p_WO):
    """Total [f_W; m_W about O] of a list of ExternallyAppliedSpatialForce."""
    f, m = np.zeros(3), np.zeros(3)
    for F in forces:
        X_WB = plant.get_body(F.body_index).EvalPoseInWorld(ctx)
        p_WQ = X_WB.multiply(F.p_BoBq_B)
        f += F.F_Bq_W.translational()
        m += F.F_Bq_W.rotational() + np.cross(p_WQ - p_WO, F.F_Bq_W.translational())
    return np.concatenate([f, m])


# ---------------------------------------------------------------- allocation from poses
def test_allocation_matrix_from_poses_equals_the_published_bluerov2_heavy_matrix():
    B = allocation_matrix(rov.thrusters())
    # Nose convention (the doc, 5.2) is the negative of the benchmark's e_i for all eight.
    np.testing.assert_allclose(-B, PUBLISHED_B_FLU, atol=1e-3)
    assert np.linalg.matrix_rank(B) == 6

    # The benchmark's Table A1 recipe (NED/FRD, rounded angles, beta_3 = 3 pi / 2), converted
    # to FLU with diag(1, -1, -1, 1, -1, -1) (the doc, 5.1 and 1).
    def Rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    r1234, r5678 = np.array([0.156, 0.111, 0.085]), np.array([0.120, 0.218, 0.0])
    e1234, e5678 = np.array([H, -H, 0.0]), np.array([0.0, 0.0, -1.0])
    cols = []
    for alpha, beta in zip((0, 5.05, 1.91, math.pi), (0, math.pi / 2, 3 * math.pi / 2, math.pi)):
        r, e = Rz(alpha) @ r1234, Rz(beta) @ e1234
        cols.append([*e, *np.cross(r, e)])
    for gamma in (0, 4.15, 1.01, math.pi):
        r = Rz(gamma) @ r5678
        cols.append([*e5678, *np.cross(r, e5678)])
    B_ned = np.array(cols).T
    B_flu = np.diag([1, -1, -1, 1, -1, -1]) @ B_ned
    np.testing.assert_allclose(-B, B_flu, atol=1e-3)


def test_full_surge_gives_the_published_force_and_the_11_Nm_pitch_coupling():
    B = allocation_matrix(rov.thrusters())
    # front horizontals full reverse, rear ones full forward (the doc, 5.3)
    f = np.array([-REV, -REV, FWD, FWD, 0, 0, 0, 0])
    w = B @ f
    X = 2 * (FWD + REV) * H  # by hand: each horizontal gives |f| / sqrt 2 along x
    assert w[0] == pytest.approx(X, abs=1e-9) and X == pytest.approx(129.2, abs=0.05)
    # the horizontals sit 8.5 cm below CG: M = r_z F_x = -0.085 X (FLU: nose up)
    assert w[4] == pytest.approx(-0.085 * X, abs=1e-9) and w[4] == pytest.approx(-11.0, abs=0.05)
    np.testing.assert_allclose(w[[1, 2, 3, 5]], 0.0, atol=1e-9)

    # The pinv allocation of a *pure* surge request cancels that moment with the verticals,
    # and (min-norm, blind to the asymmetry) loads the horizontals equally, so the reverse
    # limit binds first: X_max = 4 REV / sqrt 2 = 112.9 N, less than the 129.2 N above.
    fa, s = allocate(allocation_pseudo_inverse(B), [500, 0, 0, 0, 0, 0], [FWD] * 8, [REV] * 8)
    np.testing.assert_allclose(B @ fa, [4 * REV * H, 0, 0, 0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(np.abs(fa[:4]), REV, atol=1e-9)
    assert s == pytest.approx(4 * REV * H / 500, rel=1e-12)


# ---------------------------------------------------------------- direction-keeping scaling
def test_scaling_keeps_the_wrench_direction_and_respects_every_asymmetric_limit():
    units = rov.thrusters()
    B = allocation_matrix(units)
    P = allocation_pseudo_inverse(B)
    fwd, rev = [t.max_forward for t in units], [t.max_reverse for t in units]
    rng = np.random.default_rng(3)
    saturated = 0
    for _ in range(300):
        w = rng.normal(size=6) * np.array([120, 120, 150, 8, 8, 15]) * rng.uniform(0.05, 3.0)
        f, s = allocate(P, w, fwd, rev)
        assert 0 < s <= 1
        assert (f <= np.array(fwd) + 1e-9).all() and (f >= -np.array(rev) - 1e-9).all()
        np.testing.assert_allclose(B @ f, s * w, atol=1e-9 * max(1, np.abs(w).max()))
        if s < 1:
            saturated += 1
            # maximal along this direction for the pinv solution: a binding thruster
            margin = np.minimum(np.array(fwd) - f, f + np.array(rev))
            assert margin.min() == pytest.approx(0.0, abs=1e-9)
        else:
            np.testing.assert_allclose(B @ f, w, atol=1e-9 * max(1, np.abs(w).max()))
    assert 50 < saturated < 290  # both branches exercised

    # Asymmetry, by hand (the doc, 5.3): the vertical noses point down, so lifting uses the
    # weaker reverse thrust: 4 x 39.91 N up, 4 x 51.44 N down.
    f_up, s_up = allocate(P, [0, 0, 400, 0, 0, 0], fwd, rev)
    assert (B @ f_up)[2] == pytest.approx(4 * REV, abs=1e-9)
    f_down, _ = allocate(P, [0, 0, -400, 0, 0, 0], fwd, rev)
    assert (B @ f_down)[2] == pytest.approx(-4 * FWD, abs=1e-9)
    np.testing.assert_allclose(f_up[4:], -REV, atol=1e-9)


# ---------------------------------------------------------------- thruster dynamics
def _thruster_diagram(plant_units, command):
    builder = DiagramBuilder()
    p = builder.AddSystem(MultibodyPlant(0.0))
    _add_model(p)
    p.Finalize()
    thrusters = builder.AddSystem(Thrusters(p, plant_units, command="thrust"))
    src = builder.AddSystem(ConstantVectorSource(np.asarray(command, dtype=float)))
    builder.Connect(src.get_output_port(), thrusters.GetInputPort("thrust_command"))
    builder.Connect(p.get_body_poses_output_port(), thrusters.GetInputPort("body_poses"))
    return builder.Build(), p, thrusters


def test_thruster_step_response_is_the_first_order_lag_within_asymmetric_limits():
    T = 0.1
    diagram, p, thrusters = _thruster_diagram(rov.thrusters(time_constant=T), [100, -100, 30, -30, 51.0, -39.0, 0, 60])
    sim = _budgeted_simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    ctx = sim.get_mutable_context()
    target = np.array([FWD, -REV, 30, -30, 51.0, -39.0, 0, FWD])  # saturated where beyond limits
    for t in (T, 2 * T, 3 * T):
        sim.AdvanceTo(t)
        f = thrusters.GetOutputPort("thrust").Eval(thrusters.GetMyContextFromRoot(ctx))
        np.testing.assert_allclose(f, target * (1 - math.exp(-t / T)), atol=1e-6)
    cmd = thrusters.GetOutputPort("thrust_command_saturated").Eval(thrusters.GetMyContextFromRoot(ctx))
    np.testing.assert_allclose(cmd, target, atol=0)


def test_propeller_spatial_forces_equal_the_allocation_rotated_into_the_world(plant):
    units = rov.thrusters(time_constant=0.0, moment_ratio=0.0)
    builder = DiagramBuilder()
    thrusters = builder.AddSystem(Thrusters(plant, units, command="thrust"))
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    pctx, X_WB = _rotated_vehicle_context(plant)
    f = np.array([12.0, -30.0, 45.0, -5.0, 20.0, -39.0, 7.5, 51.0])
    tctx = thrusters.GetMyContextFromRoot(ctx)
    thrusters.GetInputPort("thrust_command").FixValue(tctx, f)
    thrusters.GetInputPort("body_poses").FixValue(tctx, plant.get_body_poses_output_port().Eval(pctx))
    forces = thrusters.GetOutputPort("spatial_forces").Eval(tctx)
    assert len(forces) == 8
    total = _sum_about_point(plant, pctx, forces, X_WB.translation())
    w_B = allocation_matrix(units) @ f
    R = X_WB.rotation().matrix()
    np.testing.assert_allclose(total, np.concatenate([R @ w_B[:3], R @ w_B[3:]]), atol=1e-10)


def test_wrench_command_is_delivered_in_the_world_scaled_when_infeasible(plant):
    """wrench_B -> allocation -> Propeller: the plant receives R_WB w (feasible) or
    s R_WB w with s on the saturation_scale port; a new command is re-allocated."""
    units = rov.thrusters(time_constant=0.0)
    thrusters = Thrusters(plant, units, command="wrench")
    tctx = thrusters.CreateDefaultContext()
    pctx, X_WB = _rotated_vehicle_context(plant)
    thrusters.GetInputPort("body_poses").FixValue(tctx, plant.get_body_poses_output_port().Eval(pctx))
    R = X_WB.rotation().matrix()
    for w, feasible in (([20.0, -10.0, 15.0, 1.0, -2.0, 3.0], True), ([300.0, 0.0, 100.0, 0.0, 0.0, 10.0], False),
                        ([0.0, 40.0, -30.0, 0.5, 0.0, -1.0], True)):
        w = np.array(w)
        thrusters.GetInputPort("wrench_B").FixValue(tctx, w)
        s = thrusters.GetOutputPort("saturation_scale").Eval(tctx)[0]
        assert (s == 1.0) if feasible else (0 < s < 1)
        total = _sum_about_point(plant, pctx, thrusters.GetOutputPort("spatial_forces").Eval(tctx), X_WB.translation())
        np.testing.assert_allclose(total, s * np.concatenate([R @ w[:3], R @ w[3:]]), atol=1e-9)


# ---------------------------------------------------------------- disturbance wrenches
def test_body_wrench_turns_with_the_body_and_world_wrench_does_not(plant):
    pctx, X_WB = _rotated_vehicle_context(plant)
    poses = plant.get_body_poses_output_port().Eval(pctx)
    p_BoQ_B = np.array([0.1, -0.2, 0.05])
    w = np.array([3.0, -1.0, 2.0, 0.3, -0.2, 0.5])
    R = X_WB.rotation().matrix()
    p_WQ = X_WB.multiply(p_BoQ_B)

    body = BodyWrench(plant, rov.VEHICLE_BODY, p_BoQ_B)
    bctx = body.CreateDefaultContext()
    body.GetInputPort("wrench_B").FixValue(bctx, w)
    body.GetInputPort("body_poses").FixValue(bctx, poses)
    total = _sum_about_point(plant, pctx, body.GetOutputPort("spatial_forces").Eval(bctx), p_WQ)
    np.testing.assert_allclose(total, np.concatenate([R @ w[:3], R @ w[3:]]), atol=1e-12)

    world = WorldWrench(plant, rov.VEHICLE_BODY, p_BoQ_B)
    wctx = world.CreateDefaultContext()
    world.get_input_port().FixValue(wctx, w)
    np.testing.assert_allclose(_sum_about_point(plant, pctx, world.get_output_port().Eval(wctx), p_WQ), w, atol=1e-12)
    const = constant_world_wrench(plant, rov.VEHICLE_BODY, w, p_BoQ_B)
    forces = const.get_output_port().Eval(const.CreateDefaultContext())
    np.testing.assert_allclose(_sum_about_point(plant, pctx, forces, p_WQ), w, atol=1e-12)


# ---------------------------------------------------------------- 3-D Gauss-Markov current
def _current_series(cfg, seed, n):
    builder = DiagramBuilder()
    current = builder.AddSystem(OceanCurrent(cfg))
    log = LogVectorOutput(current.get_output_port(), builder, cfg.sample_period)
    diagram = builder.Build()
    sim = _budgeted_simulator(diagram)
    diagram.SetRandomContext(sim.get_mutable_context(), RandomGenerator(seed))
    sim.AdvanceTo(n * cfg.sample_period)
    return log.FindLog(sim.get_context()).data().T


def test_gauss_markov_current_has_the_stationary_variance_and_correlation_time():
    # h / T = 0.5: an Euler step (phi = 1 - h/T) or a gain without sqrt(1 - phi^2) would be
    # far off (variance x 1.33 or x 1.58), so the exact discretization is what is tested.
    T, h = 1.0, 0.5
    sigma = np.array([0.03, 0.05, 0.01])
    mean = np.array([0.2, -0.1, 0.02])
    cfg = GaussMarkovCurrent(mean_W=list(mean), time_constant=T, stddev=list(sigma), sample_period=h)
    V = _current_series(cfg, seed=11, n=40000)
    np.testing.assert_allclose(V[0], mean, atol=0)  # starts at the mean
    x = V[100:] - mean
    std = x.std(axis=0)
    np.testing.assert_allclose(std / sigma, 1.0, atol=0.03)
    np.testing.assert_allclose(x.mean(axis=0) / sigma, 0.0, atol=0.05)
    for lag in (1, 2):
        rho = (x[lag:] * x[:-lag]).mean(axis=0) / x.var(axis=0)
        np.testing.assert_allclose(rho, math.exp(-lag * h / T), atol=0.02)
    T_est = -h / np.log((x[1:] * x[:-1]).mean(axis=0) / x.var(axis=0))
    np.testing.assert_allclose(T_est, T, rtol=0.06)
    cross = (x[:, 0] * x[:, 1]).mean() / (std[0] * std[1])
    assert abs(cross) < 0.03  # independent axes
    # reproducible from the seed, different for another seed
    np.testing.assert_array_equal(_current_series(cfg, 11, 50), V[:51])
    assert not np.array_equal(_current_series(cfg, 12, 50), V[:51])


# ---------------------------------------------------------------- sensors
def _sensor_diagram(plant, cfg, x_true):
    builder = DiagramBuilder()
    sensors = builder.AddSystem(StateSensors(plant, cfg))
    src = builder.AddSystem(ConstantVectorSource(np.asarray(x_true, dtype=float)))
    builder.Connect(src.get_output_port(), sensors.GetInputPort("state"))
    return builder.Build(), sensors


def test_sensor_lag_follows_the_first_order_step_response_per_channel(plant):
    nq, nv = plant.num_positions(), plant.num_velocities()
    Tq, Tv = 0.02, 0.05
    x0 = np.concatenate([default_positions(plant), np.zeros(nv)])
    x1 = x0.copy()
    q1 = RotationMatrix(RollPitchYaw(0.3, -0.2, 1.0)).ToQuaternion().wxyz()
    x1[:4] = q1
    x1[4:nq] += np.array([1.0, -2.0, 0.5, 0.3, -0.4, 0.2, 0.1])
    x1[nq:] = np.linspace(-0.5, 0.5, nv)
    cfg = StateSensorConfig(noise_enabled=False, time_constant_q=Tq, time_constant_v=Tv)
    diagram, sensors = _sensor_diagram(plant, cfg, x1)
    sim = _budgeted_simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    sensors.set_initial_state(sim.get_mutable_context(), x0)
    sctx = sensors.GetMyContextFromRoot(sim.get_context())
    assert sensors.position_names == list(plant.GetPositionNames())
    for t in (0.01, 0.03, 0.1):
        sim.AdvanceTo(t)
        q = sensors.GetOutputPort("q_measured").Eval(sctx)
        v = sensors.GetOutputPort("v_measured").Eval(sctx)
        lag_q = x1[:nq] + (x0[:nq] - x1[:nq]) * math.exp(-t / Tq)
        np.testing.assert_allclose(q[4:], lag_q[4:], atol=1e-7)
        np.testing.assert_allclose(v, x1[nq:] + (x0[nq:] - x1[nq:]) * math.exp(-t / Tv), atol=1e-7)
        # quaternion: lagged component-wise, then renormalised (documented choice)
        np.testing.assert_allclose(q[:4], lag_q[:4] / np.linalg.norm(lag_q[:4]), atol=1e-7)


def test_attitude_noise_is_a_small_rotation_about_the_body_axes():
    R_WB = RotationMatrix(RollPitchYaw(0.5, 0.9, -2.0))
    q = R_WB.ToQuaternion().wxyz()
    dtheta = np.array([0.02, -0.03, 0.01])
    qm = attitude_noise.perturb(2.5 * q, dtheta)  # any scale: renormalised first
    angle = np.linalg.norm(dtheta)
    R_noise = RotationMatrix(AngleAxis(angle, dtheta / angle)).matrix()
    R_meas = RotationMatrix(Quaternion(np.array(qm))).matrix()
    np.testing.assert_allclose(R_meas, R_WB.matrix() @ R_noise, atol=1e-12)  # body frame: R_WB R(dtheta)
    np.testing.assert_allclose(attitude_noise.rotation_vector_error(q, qm), dtheta, atol=1e-12)


def test_sensor_noise_statistics_and_seeding(plant):
    nq, nv = plant.num_positions(), plant.num_velocities()
    x = np.concatenate([default_positions(plant), np.linspace(-0.3, 0.3, nv)])
    x[:4] = RotationMatrix(RollPitchYaw(0.2, 0.4, -1.1)).ToQuaternion().wxyz()
    cfg = StateSensorConfig(dynamics_enabled=False, attitude_std=2e-3, position_std=5e-3, joint_angle_std=1e-3,
                            angular_rate_std=4e-3, linear_rate_std=6e-3, joint_rate_std=2e-3, sample_period=0.01)

    def run(seed, n):
        diagram, sensors = _sensor_diagram(plant, cfg, x)
        sim = _budgeted_simulator(diagram)
        diagram.SetRandomContext(sim.get_mutable_context(), RandomGenerator(seed))
        sctx = sensors.GetMyContextFromRoot(sim.get_context())
        qs, vs = [], []
        for k in range(n):
            sim.AdvanceTo((k + 0.5) * cfg.sample_period)
            qs.append(sensors.GetOutputPort("q_measured").Eval(sctx).copy())
            vs.append(sensors.GetOutputPort("v_measured").Eval(sctx).copy())
        return np.array(qs), np.array(vs)

    n = 4000
    qs, vs = run(5, n)
    sig_v = np.array([4e-3] * 3 + [6e-3] * 3 + [2e-3] * 4)
    z = (vs - x[nq:]) / sig_v
    np.testing.assert_allclose(z.std(axis=0), 1.0, atol=0.05)
    np.testing.assert_allclose(z.mean(axis=0), 0.0, atol=0.07)
    sig_p = np.array([5e-3] * 3 + [1e-3] * 4)
    zp = (qs[:, 4:] - x[4:nq]) / sig_p
    np.testing.assert_allclose(zp.std(axis=0), 1.0, atol=0.05)
    # quaternion: unit norm, error a rotation vector with sigma per body axis
    np.testing.assert_allclose(np.linalg.norm(qs[:, :4], axis=1), 1.0, atol=1e-12)
    err = np.array([attitude_noise.rotation_vector_error(x[:4], qm) for qm in qs[:, :4]])
    np.testing.assert_allclose(err.std(axis=0) / 2e-3, 1.0, atol=0.05)
    np.testing.assert_allclose(err.mean(axis=0) / 2e-3, 0.0, atol=0.07)
    # a new draw each sample (not one held value), and reproducible from the seed
    assert np.abs(np.corrcoef(z[1:, 0], z[:-1, 0])[0, 1]) < 0.05
    q2, v2 = run(5, 20)
    np.testing.assert_array_equal(v2, vs[:20])
    np.testing.assert_array_equal(q2, qs[:20])
    assert not np.array_equal(run(6, 20)[1], vs[:20])


# ---------------------------------------------------------------- the shipped model
def test_model_loads_with_the_documented_sizes_masses_kinematics_and_trim(plant):
    assert plant.num_positions() == 7 + 4 and plant.num_velocities() == 6 + 4
    assert plant.num_actuators() == 4
    # no plant-side effort clamp (the water's added-mass solve must see the applied torque)
    from pydrake.multibody.tree import JointActuatorIndex

    assert all(math.isinf(plant.get_joint_actuator(JointActuatorIndex(i)).effort_limit()) for i in range(4))
    masses = {"bluerov2": 13.5, "alpha_base": 0.341, "alpha_shoulder": 0.194, "alpha_upper_arm": 0.429,
              "alpha_elbow": 0.115, "alpha_forearm": 0.310}  # the doc, 2 and 8.2
    for name, m in masses.items():
        assert plant.GetBodyByName(name).default_mass() == pytest.approx(m, abs=1e-12)
    ctx = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(ctx) == pytest.approx(13.5 + 1.389, abs=1e-9)
    I = plant.GetBodyByName("bluerov2").default_rotational_inertia().CopyToFullMatrix3()
    np.testing.assert_allclose(I, np.diag([0.26, 0.23, 0.37]), atol=1e-12)
    np.testing.assert_allclose(plant.GetBodyByName("bluerov2").default_com(), 0.0, atol=0)
    # The doc's forward kinematics at q0 = (pi, pi/2, 3.0, 0) (8.4): shoulder D, elbow C, TCP.
    plant.SetPositions(ctx, default_positions(plant))
    np.testing.assert_allclose(plant.GetBodyByName("alpha_upper_arm").EvalPoseInWorld(ctx).translation(), [0.21, 0, -0.167], atol=1e-3)
    np.testing.assert_allclose(plant.GetBodyByName("alpha_elbow").EvalPoseInWorld(ctx).translation(), [0.355, 0, -0.207], atol=1e-3)
    np.testing.assert_allclose(plant.GetFrameByName(rov.TCP_FRAME).CalcPoseInWorld(ctx).translation(), [0.529, 0, -0.211], atol=1e-3)

    # hydrodynamic description (the shipped scenario's water bodies): the doc's volumes (2, 8.3)
    bodies = _scenario_bodies(plant)
    assert [b.body for b in bodies] == [rov.VEHICLE_BODY, *rov.ARM_BODIES]
    V = {b.body: b.volume for b in bodies}
    assert V["bluerov2"] == 0.0134
    for name, expected in (("alpha_base", 1.885e-4), ("alpha_upper_arm", 1.822e-4), ("alpha_forearm", 1.759e-4)):
        assert V[name] == pytest.approx(expected, rel=1e-3)
    assert sum(V[n] for n in rov.ARM_BODIES) == pytest.approx(6.30e-4, rel=2e-3)
    np.testing.assert_allclose(bodies[0].p_BoBc_B, [0, 0, 0.01])

    # Trim (8.5), by hand: the net weight (13.5 + 1.389) g - rho g (0.0134 + arm volume)
    # = 8.43 N, so V_t = 8.43 / (rho g) = 8.6e-4 m^3; the arm's in-water weight 7.45 N at
    # x = 0.28 m gives 2.016 N m nose down, cancelled by the float at x = 2.016 / 8.43 = 0.239 m
    # (the doc's 0.27 m divides by 7.45 N and forgets the vehicle's own -0.98 N).
    g, rho = 9.81, 1000.0
    vol, p_t = level_trim(plant, default_positions(plant), bodies, rho, vehicle_body=rov.VEHICLE_BODY, g=g)
    net = (13.5 + 1.389) * g - rho * g * (0.0134 + sum(V[n] for n in rov.ARM_BODIES))
    assert vol == pytest.approx(net / (rho * g), rel=1e-12) and vol == pytest.approx(8.6e-4, rel=0.01)
    # Independent of level_trim's per-body sum: the plant's composite CoM (the vehicle's CoM
    # is at Bo, so M x_cm = the arm's first mass moment) and the centroids of the volumes.
    # S = sum of x_i F_i over the vertical forces; the float at x_t cancels it: x_t = -S / F_t.
    x_cm = plant.CalcCenterOfMassPositionInWorld(ctx)[0]
    S = -(13.5 + 1.389) * g * x_cm
    for b in bodies:
        S += rho * g * b.volume * plant.GetBodyByName(b.body).EvalPoseInWorld(ctx).multiply(b.p_BoBc_B)[0]
    assert p_t[0] == pytest.approx(-S / (vol * rho * g), abs=1e-12)
    assert p_t[0] == pytest.approx(0.239, abs=1e-3) and abs(p_t[1]) < 1e-12


def test_hanging_arm_configuration_is_a_stable_zero_torque_rest(plant):
    """At the shipped scenario's start, HANGING_ARM_POSITIONS (vehicle level), the in-water
    weight of the links beyond D, and beyond C, acts through that joint's (horizontal) axis:
    sum (x_i - x_J) F_i = 0. Turning D or C a little makes a restoring moment (the links hang
    below the axis)."""
    g, rho = 9.81, 1000.0
    bodies = {b.body: b for b in _scenario_bodies(plant)}
    ctx = plant.CreateDefaultContext()

    def moments(arm):
        plant.SetPositions(ctx, default_positions(plant, arm))
        out = []
        for joint, distal in (("axis_d", rov.ARM_BODIES[2:]), ("axis_c", rov.ARM_BODIES[3:])):
            J = plant.GetJointByName(joint)
            X_WJ = J.frame_on_child().CalcPoseInWorld(ctx)
            axis_W = X_WJ.rotation().multiply(J.revolute_axis())
            assert abs(axis_W[2]) < 1e-12  # horizontal axis
            m = 0.0
            for name in distal:
                X_WL = plant.GetBodyByName(name).EvalPoseInWorld(ctx)
                for p_L, F in ((plant.GetBodyByName(name).default_com(), -rov.ARM_LINK_MASSES[name] * g),
                               (bodies[name].p_BoBc_B, rho * g * bodies[name].volume)):
                    r = X_WL.multiply(p_L) - X_WJ.translation()
                    m += np.cross(r, [0.0, 0.0, F]) @ axis_W
            out.append(m)
        return np.array(out)

    hang = np.array(load_scenario(SCENARIO).initial.joint_positions)  # = rov.HANGING_ARM_POSITIONS (below)
    np.testing.assert_allclose(moments(hang), 0.0, atol=1e-7)
    for k in (1, 2):  # D, C: a small turn gives a moment against it
        d = np.zeros(4)
        d[k] = 1e-3
        assert moments(hang + d)[k - 1] < 0 < moments(hang - d)[k - 1]


def test_open_loop_bluerov2_at_rest_stays_at_rest_with_trim_and_hold_torques():
    """Water on, still water, no thrust, no disturbance: trimmed and held, nothing moves,
    from the hanging rest and from the doc's stretched pose (constant hold torques).
    Fails if the float, the hold torques, or the wiring of buoyancy/gravity were wrong."""
    quiet = load_scenario(SCENARIO)
    quiet = apply_overrides(quiet, ["open_loop.wrench_B=0", "current=!ConstantCurrent {velocity_W: [0, 0, 0]}", "disturbances=[]",
                                    "sensors.noise_enabled=false", "sensors.dynamics_enabled=false", "log_period=0.1"])
    assert quiet.open_loop.joint_torques == []  # the hold torques of the initial configuration
    for arm in (rov.HANGING_ARM_POSITIONS, rov.DEFAULT_ARM_POSITIONS):
        scenario = apply_overrides(quiet, [f"initial.joint_positions={list(arm)}"])
        sim, series = run(scenario, 1.0, budget_s=60.0)
        np.testing.assert_allclose(series["q"][0, 7:], arm, atol=0)
        v = sim.plant.GetVelocities(sim.plant.GetMyContextFromRoot(sim.simulator.get_context()))
        np.testing.assert_allclose(v, 0.0, atol=1e-9)


# ---------------------------------------------------------------- the shipped scenario = the cited module
def _assert_same_hydro_body(got, expected):
    got, expected = got.validated(), expected.validated()
    assert got.body == expected.body and got.volume == expected.volume, got.body
    for field in ("p_BoBc_B", "p_BoBr_B", "added_mass", "linear_damping", "quadratic_damping"):
        np.testing.assert_array_equal(getattr(got, field), getattr(expected, field), err_msg=f"{got.body}.{field}")
    assert len(got.drag_elements) == len(expected.drag_elements), got.body
    for a, b in zip(got.drag_elements, expected.drag_elements):
        for field in ("points_B", "coefficients", "projector"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=f"{got.body} drag {field}")


def test_the_shipped_scenario_holds_the_numbers_of_the_cited_module():
    """bluerov2_heavy_alpha.yaml is what runs; auvms_drake/vehicles/bluerov2_heavy.py is the
    record that cites each number. Every number the module holds is in the file, exactly:
    the model and its frames, the water density, the vehicle's volume, centre of buoyancy
    and coefficients, each link's cylinder, the eight thrusters, the effort limit and the
    hanging arm's start (and the hydrodynamic bodies built from both are identical)."""
    scenario = load_scenario(SCENARIO)
    model = scenario.model
    assert (model.file, model.vehicle_body, model.tool_frame) == (rov.MODEL_URL, rov.VEHICLE_BODY, rov.TCP_FRAME)
    water = scenario.water
    assert water.enabled and water.trim_float and water.density == rov.WATER_DENSITY

    # The vehicle's coefficients ([2]-[4]): one !Coefficients entry, the diagonals as listed.
    vehicle = [b for b in water.bodies if b.body == rov.VEHICLE_BODY]
    assert len(vehicle) == 1 and isinstance(vehicle[0], Coefficients)
    v = vehicle[0]
    assert v.volume == rov.VEHICLE_VOLUME and v.p_BoBc_B == list(rov.P_BOBCB_B) and v.p_BoBr_B == [0.0, 0.0, 0.0]
    assert v.added_mass == list(rov.ADDED_MASS)
    assert v.linear_damping == list(rov.LINEAR_DAMPING)
    assert v.quadratic_damping == list(rov.QUADRATIC_DAMPING)
    _assert_same_hydro_body(hydro_body(v, water.density), rov.vehicle_hydro())

    # The arm links ([8.2], [8.3]): one !Cylinder per link, the module's radius, length, axis,
    # centre and drag coefficient; the strip-theory bodies built from them are the module's.
    links = [b for b in water.bodies if b.body != rov.VEHICLE_BODY]
    assert [b.body for b in links] == list(rov.ARM_BODIES) == list(rov.LINK_CYLINDERS)
    for cylinder, expected in zip(links, rov.arm_hydro(rho=water.density)):
        assert isinstance(cylinder, Cylinder), cylinder.body
        length, axis, centre = rov.LINK_CYLINDERS[cylinder.body]
        assert cylinder.radius == rov.LINK_RADIUS and cylinder.length == length, cylinder.body
        assert cylinder.axis_B == list(axis) and cylinder.p_BoC_B == list(centre), cylinder.body
        assert cylinder.drag_coefficient == rov.LINK_DRAG_COEFFICIENT, cylinder.body
        _assert_same_hydro_body(hydro_body(cylinder, water.density), expected)

    # The thrusters ([5.2], [5.3], [6]): names, poses, limits, lag, no propeller moment, in order.
    units = scenario.thrusters.units
    assert [(u.name, tuple(u.p_BoT_B), tuple(u.axis_B)) for u in units] == [
        (name, tuple(p), tuple(d)) for name, p, d in rov.THRUSTER_TABLE]
    for got, expected in zip(thruster_units(scenario), rov.thrusters()):
        assert (got.name, got.body) == (expected.name, expected.body) == (got.name, rov.VEHICLE_BODY)
        np.testing.assert_array_equal(got.p_BoT_B, expected.p_BoT_B)
        np.testing.assert_array_equal(got.axis_B, expected.axis_B)
        assert (got.max_forward, got.max_reverse) == (rov.T200_MAX_FORWARD, rov.T200_MAX_REVERSE)
        assert (got.time_constant, got.moment_ratio) == (rov.T200_TIME_CONSTANT, 0.0) == (expected.time_constant, expected.moment_ratio)
    np.testing.assert_array_equal(allocation_matrix(thruster_units(scenario)), allocation_matrix(rov.thrusters()))

    # The arm: [7.1]'s effort limit on every motor (one value for all), no motor lag; the
    # hanging rest as the start, with the vehicle level at the origin and at rest.
    assert scenario.joints.motors.max_torque == [rov.JOINT_EFFORT_LIMIT] and scenario.joints.motors.joints == []
    assert scenario.joints.motors.time_constant == 0.0
    assert scenario.initial.joint_positions == list(rov.HANGING_ARM_POSITIONS)
    assert scenario.initial.p_WBo == [0.0] * 3 and scenario.initial.rpy_WB == [0.0] * 3 and scenario.initial.twist_B == [0.0] * 6

    # And the plant the file names has the module's rigid-body numbers ([2], [8.2]).
    plant = MultibodyPlant(0.0)
    _add_model(plant)
    plant.Finalize()
    assert plant.GetBodyByName(rov.VEHICLE_BODY).default_mass() == rov.VEHICLE_MASS
    I = plant.GetBodyByName(rov.VEHICLE_BODY).default_rotational_inertia().CopyToFullMatrix3()
    np.testing.assert_allclose(I, np.diag(rov.VEHICLE_INERTIA), atol=1e-12)  # Drake keeps it per unit mass
    for name, mass in rov.ARM_LINK_MASSES.items():
        assert plant.GetBodyByName(name).default_mass() == mass, name
    assert [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()] == list(rov.ARM_JOINTS)


def test_a_3d_file_of_the_previous_release_loads_to_the_equivalent_scenario(tmp_path):
    """scenario/legacy.py: a `kind: vehicle3d` file of 0.1 (the BlueROV2 defaults under it, its
    old keys and tags) loads to the same Scenario as the file written for this release."""
    import dataclasses

    from auvms_drake.scenario import dump_scenario

    old = tmp_path / "old.yaml"
    old.write_text(
        "kind: vehicle3d\n"
        "name: still\n"
        "duration: 3.0\n"
        "disturbance: {frame: none}\n"
        "current: !ConstantCurrent3D {velocity_W: [0, 0, 0]}\n"
        "model: {joint_effort_limits: [5, 5, 5, 5]}\n"
        "open_loop: {wrench_B: [0, 0, 0, 0, 0, 0]}\n"
    )
    new = tmp_path / "new.yaml"
    new.write_text(
        "extends: bluerov2_heavy_alpha\n"
        "name: still\n"
        "duration: 3.0\n"
        "disturbances: []\n"
        "current: !ConstantCurrent {velocity_W: [0, 0, 0]}\n"
        "joints: {motors: {max_torque: [5, 5, 5, 5]}}\n"
        "open_loop: {wrench_B: [0, 0, 0, 0, 0, 0]}\n"
    )
    def same(a, b):
        # Drake's SimulatorConfig has no ==: compared by its YAML, every other branch as dataclasses.
        return (dataclasses.replace(a, simulator=None) == dataclasses.replace(b, simulator=None)
                and dump_scenario(a) == dump_scenario(b))

    a, b = load_scenario(str(old)), load_scenario(str(new))
    assert same(a, b)
    # What was translated, and what the shipped file gave underneath.
    assert a.disturbances == [] and a.joints.motors.max_torque == [5.0] * 4
    assert type(a.current).__name__ == "ConstantCurrent" and a.current.velocity_W == [0.0] * 3
    shipped = load_scenario(SCENARIO)
    assert a.thrusters == shipped.thrusters and a.water == shipped.water and a.controller == shipped.controller
    assert a.model == shipped.model and a.initial == shipped.initial and a.sensors == shipped.sensors
    # A 0.1 world push (the study's default wrench when only the frame was given) is the one
    # !Wrench entry on the vehicle; frame body keeps its frame.
    for frame in ("world", "body"):
        old.write_text(f"kind: vehicle3d\ndisturbance: {{frame: {frame}}}\n")
        new.write_text(f"extends: bluerov2_heavy_alpha\ndisturbances: [!Wrench {{body: bluerov2, frame: {frame}, "
                       "wrench: [2.0, 1.0, 0.0, 0.0, 0.0, 0.05]}]\n")
        assert same(load_scenario(str(old)), load_scenario(str(new))), frame
    # 0.1's 3-D current without a tag (as 0.1's own scenario.yaml dumps wrote its default) was
    # the Gauss-Markov one; this release's untagged current is the constant one.
    old.write_text("kind: vehicle3d\ncurrent: {mean_W: [0.1, -0.2, 0.0], time_constant: 5.0}\n")
    new.write_text("extends: bluerov2_heavy_alpha\ncurrent: !GaussMarkovCurrent {mean_W: [0.1, -0.2, 0.0], time_constant: 5.0}\n")
    a, b = load_scenario(str(old)), load_scenario(str(new))
    assert same(a, b) and type(a.current).__name__ == "GaussMarkovCurrent" and a.current.time_constant == 5.0


# ---------------------------------------------------------------- options the planar AUVMS uses
# (a thruster block on some wrench axes and without Propeller, per-channel sensor time
# constants, joint motors with a generalized-force selection)


def test_wrench_axes_command_the_named_components_and_zero_the_others(plant):
    """Commanding [X, Z, N] equals commanding the full wrench with Y = K = M = 0."""
    units = rov.thrusters(time_constant=0.0)
    axes = ("X", "Z", "N")
    assert wrench_axis_indices(axes) == [0, 2, 5]
    some = Thrusters(plant, units, wrench_axes=axes)
    full = Thrusters(plant, units)
    c_some, c_full = some.CreateDefaultContext(), full.CreateDefaultContext()
    assert some.GetInputPort("wrench_B").size() == 3
    B = allocation_matrix(units)
    for w3 in ([20.0, -15.0, 3.0], [300.0, 50.0, 10.0]):  # feasible, then scaled down
        w6 = np.zeros(6)
        w6[[0, 2, 5]] = w3
        some.GetInputPort("wrench_B").FixValue(c_some, w3)
        full.GetInputPort("wrench_B").FixValue(c_full, w6)
        f = some.GetOutputPort("thrust_command_saturated").Eval(c_some)
        np.testing.assert_allclose(f, full.GetOutputPort("thrust_command_saturated").Eval(c_full), atol=1e-12)
        s = some.GetOutputPort("saturation_scale").Eval(c_some)[0]
        np.testing.assert_allclose(B @ f, s * w6, atol=1e-9)  # delivered: the request, scaled
    with pytest.raises(ValueError, match="wrench axes"):
        Thrusters(plant, units, wrench_axes=("X", "W"))


def test_thrusters_without_propellers_need_no_plant_and_lag_the_allocation():
    units = [t for t in rov.thrusters(time_constant=0.2)]
    block = Thrusters(None, units, propellers=False)
    names = {block.get_input_port(i).get_name() for i in range(block.num_input_ports())}
    outputs = {block.get_output_port(i).get_name() for i in range(block.num_output_ports())}
    assert names == {"wrench_B"} and "spatial_forces" not in outputs and "thrust" in outputs
    sim = _budgeted_simulator(block)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    ctx = sim.get_mutable_context()
    block.GetInputPort("wrench_B").FixValue(ctx, [30.0, 0.0, 20.0, 0.0, 0.0, 2.0])
    f_cmd = block.GetOutputPort("thrust_command_saturated").Eval(ctx).copy()
    sim.AdvanceTo(0.3)
    np.testing.assert_allclose(block.GetOutputPort("thrust").Eval(ctx), f_cmd * (1 - math.exp(-0.3 / 0.2)), atol=1e-7)


def test_per_channel_sensor_time_constants(plant):
    nq, nv = plant.num_positions(), plant.num_velocities()
    Tq = np.linspace(0.01, 0.05, nq)
    Tv = np.linspace(0.02, 0.08, nv)
    x0 = np.concatenate([default_positions(plant), np.zeros(nv)])
    x1 = x0.copy()
    x1[4:nq] += np.linspace(-1.0, 1.0, nq - 4)  # the quaternion stays: its lag renormalises
    x1[nq:] = np.linspace(-0.5, 0.5, nv)
    cfg = StateSensorConfig(noise_enabled=False, time_constants_q=Tq.tolist(), time_constants_v=Tv.tolist())
    builder = DiagramBuilder()
    sensors = builder.AddSystem(StateSensors(plant, cfg))
    src = builder.AddSystem(ConstantVectorSource(x1))
    builder.Connect(src.get_output_port(), sensors.GetInputPort("state"))
    diagram = builder.Build()
    sim = _budgeted_simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    sensors.set_initial_state(sim.get_mutable_context(), x0)
    sctx = sensors.GetMyContextFromRoot(sim.get_context())
    t = 0.03
    sim.AdvanceTo(t)
    q = sensors.GetOutputPort("q_measured").Eval(sctx)
    v = sensors.GetOutputPort("v_measured").Eval(sctx)
    np.testing.assert_allclose(q[4:], (x1[:nq] + (x0[:nq] - x1[:nq]) * np.exp(-t / Tq))[4:], atol=1e-7)
    np.testing.assert_allclose(v, x1[nq:] + (x0[nq:] - x1[nq:]) * np.exp(-t / Tv), atol=1e-7)
    with pytest.raises(ValueError, match=f"time_constants_v must have {nv} values"):
        StateSensors(plant, StateSensorConfig(time_constants_v=[0.01]))


def test_joint_motors_with_a_selection_on_the_3d_plant(plant):
    """The selection puts each motor's torque on its joint's velocity index; the limit holds."""
    joints = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()][:2]
    S = joint_selection(plant, joints)
    expected = np.zeros((plant.num_velocities(), 2))
    for j, name in enumerate(joints):
        expected[plant.GetJointByName(name).velocity_start(), j] = 1.0
    np.testing.assert_array_equal(S, expected)
    motors = JointMotors([5.0, 3.0], 0.0, None, selection=S)
    ctx = motors.CreateDefaultContext()
    motors.GetInputPort("torque_command").FixValue(ctx, [2.0, -7.0])
    np.testing.assert_array_equal(motors.GetOutputPort("torque").Eval(ctx), [2.0, -3.0])
    np.testing.assert_array_equal(motors.GetOutputPort("generalized_force").Eval(ctx), S @ [2.0, -3.0])
    with pytest.raises(ValueError, match="velocities, expected 1"):
        joint_selection(plant, ["bluerov2"])  # the floating base: 6 velocities
