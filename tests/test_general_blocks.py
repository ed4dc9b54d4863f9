"""The general blocks that the paper's AUVMS needed, on models of their own, against analytic
results: joint friction on any joint, joint motors with their lag, the disturbance forms
(a sinusoidal world wrench, a body-frame moment, the paper's end-effector force and joint
torques), holds latched at t = 0, and the vehicle's start on the tool point."""

import math
import textwrap

import numpy as np
import pytest

from auvms_drake.scenario import apply_overrides, load_scenario, scenario_from_yaml
from auvms_drake.simulation.plant_model import scenario_plant, tool_point_W
from conftest import make_scenario, run

RHO = 1000.0


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def _sphere_model(tmp_path, mass, radius):
    """A solid sphere on a free-floating joint (its own vehicle), centre of mass at its origin."""
    inertia = 0.4 * mass * radius**2
    return _write(tmp_path, "sphere.urdf", f"""\
        <?xml version="1.0"?>
        <robot name="sphere">
          <link name="ball">
            <inertial><mass value="{mass}"/><inertia ixx="{inertia}" iyy="{inertia}" izz="{inertia}" ixy="0" ixz="0" iyz="0"/></inertial>
          </link>
        </robot>
        """)


def _sphere_scenario(tmp_path, disturbance_yaml, duration=2.0, mass=None, radius=0.1):
    """A neutrally buoyant sphere with drag off in still water (added mass rho V / 2), only
    the disturbance acting: nothing else moves it."""
    volume = 4.0 / 3.0 * math.pi * radius**3
    mass = RHO * volume if mass is None else mass
    model = _sphere_model(tmp_path, mass, radius)
    text = f"""\
        name: sphere
        duration: {duration}
        model: {{file: {model}, vehicle_body: ball}}
        water:
          density: {RHO}
          bodies: [!Sphere {{body: ball, radius: {radius}, drag_coefficient: 0.0}}]
        disturbances: [{disturbance_yaml}]
        simulator: {{integration_scheme: runge_kutta3, max_step_size: 0.001, use_error_control: false}}
        """
    return scenario_from_yaml(textwrap.dedent(text)), mass, volume


def test_a_sinusoidal_world_force_accelerates_a_sphere_with_its_added_mass(tmp_path):
    # (m + m_a) x'' = F sin(w t), x(0) = x'(0) = 0: x' = F / (M w) (1 - cos w t),
    # x = F / (M w^2) (w t - sin w t), with m_a = rho V / 2 (potential flow). The force acts
    # along world x at the centre: no rotation, no other motion.
    F, f_hz = 3.0, 0.5
    scenario, mass, volume = _sphere_scenario(
        tmp_path, f"!Wrench {{body: ball, frame: world, wrench: [0, 0, 0, 0, 0, 0], amplitude: [{F}, 0, 0, 0, 0, 0], frequency_hz: {f_hz}}}")
    _, series = run(scenario)
    M = mass + 0.5 * RHO * volume
    w = 2 * math.pi * f_hz
    t = series["t"]
    x = F / (M * w * w) * (w * t - np.sin(w * t))
    xdot = F / (M * w) * (1 - np.cos(w * t))
    assert np.allclose(series["p_WBo"][:, 0], x, rtol=0, atol=1e-7 * np.max(np.abs(x)) + 1e-12)
    assert np.allclose(series["nu_B"][:, 0], xdot, rtol=0, atol=1e-6 * np.max(np.abs(xdot)))
    assert np.max(np.abs(series["p_WBo"][:, 1:])) < 1e-9 and np.max(np.abs(series["rpy_WB"])) < 1e-9
    # Without the added mass the sphere would move 1.5x as far: the test tells them apart.
    assert np.max(np.abs(F / (mass * w * w) * (w * t - np.sin(w * t)) - series["p_WBo"][:, 0])) > 0.1 * np.max(x)


def test_a_body_frame_moment_spins_the_sphere_at_its_rigid_inertia(tmp_path):
    # A sphere has no rotational added mass: I psi'' = N_z, psi = N t^2 / (2 I). The moment is
    # body-fixed (Propeller, C++), about z, so it stays about the world's z as the sphere turns.
    N, radius = 0.02, 0.1
    scenario, mass, _ = _sphere_scenario(tmp_path, f"!Wrench {{body: ball, frame: body, wrench: [0, 0, 0, 0, 0, {N}]}}",
                                         radius=radius)
    _, series = run(scenario)
    inertia = 0.4 * mass * radius**2
    t = series["t"]
    yaw = np.unwrap(series["rpy_WB"][:, 2])
    assert np.allclose(yaw, N * t * t / (2 * inertia), rtol=0, atol=1e-6 * np.max(yaw))
    assert np.max(np.abs(series["p_WBo"])) < 1e-9


def test_a_body_frame_force_turns_with_a_spinning_sphere(tmp_path):
    # The sphere spins at r0 about z (no torque acts: it keeps spinning); a constant force F along
    # its own x axis then points along [cos r0 t, sin r0 t] in W, so M v' = F [cos, sin]:
    # v = F / (M r0) [sin r0 t, 1 - cos r0 t]. A world-fixed force would give v = F t / M along x.
    F, r0 = 2.0, 1.5
    scenario, mass, volume = _sphere_scenario(tmp_path, f"!Wrench {{body: ball, frame: body, wrench: [{F}, 0, 0, 0, 0, 0]}}")
    scenario = apply_overrides(scenario, [f"initial.twist_B=[0, 0, 0, 0, 0, {r0}]"])
    _, series = run(scenario)
    M = mass + 0.5 * RHO * volume
    t = series["t"]
    v_W = np.column_stack([F / (M * r0) * np.sin(r0 * t), F / (M * r0) * (1 - np.cos(r0 * t))])
    yaw = series["rpy_WB"][:, 2]
    c, s = np.cos(yaw), np.sin(yaw)
    nu = series["nu_B"]
    logged_W = np.column_stack([c * nu[:, 0] - s * nu[:, 1], s * nu[:, 0] + c * nu[:, 1]])
    assert np.allclose(logged_W, v_W, rtol=0, atol=1e-6 * np.max(np.abs(v_W)))
    assert np.allclose(np.unwrap(yaw), r0 * t, rtol=0, atol=1e-9)


def _wheel_model(tmp_path, wheel_inertia):
    """A massive hull (its own floating vehicle, 1e6 kg and kg m^2, so that its reaction to
    the wheel is negligible) carrying a wheel on a revolute joint along z through the
    wheel's centre of mass."""
    return _write(tmp_path, "wheel.urdf", f"""\
        <?xml version="1.0"?>
        <robot name="wheel">
          <link name="hull"><inertial><mass value="1e6"/><inertia ixx="1e6" iyy="1e6" izz="1e6" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <link name="wheel"><inertial><mass value="1"/><inertia ixx="{wheel_inertia}" iyy="{wheel_inertia}" izz="{wheel_inertia}" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <joint name="spin" type="continuous"><parent link="hull"/><child link="wheel"/><axis xyz="0 0 1"/></joint>
        </robot>
        """)


def _wheel_scenario(tmp_path, friction, w0=2.0, inertia=0.05, duration=1.0):
    model = _wheel_model(tmp_path, inertia)
    text = f"""\
        name: wheel
        duration: {duration}
        model: {{file: {model}, vehicle_body: hull}}
        water: {{enabled: false}}
        joints: {{friction: {friction}}}
        initial: {{joint_velocities: [{w0}]}}
        simulator: {{integration_scheme: runge_kutta3, max_step_size: 0.001, use_error_control: false}}
        """
    return scenario_from_yaml(textwrap.dedent(text))


def _joint_rate(series):
    names = [str(n) for n in series["v_names"]]
    return series["v"][:, names.index(next(n for n in names if n.startswith("spin")))]


def test_viscous_joint_friction_decays_a_spinning_wheel_exponentially(tmp_path):
    # I w' = -b w: w = w0 exp(-b t / I), on a joint of a model with no other friction.
    b, inertia, w0 = 0.1, 0.05, 2.0
    scenario = _wheel_scenario(tmp_path, f"{{enabled: true, joints: [spin], coulomb: [0.0], viscous: [{b}]}}", w0, inertia)
    _, series = run(scenario)
    w = _joint_rate(series)
    expected = w0 * np.exp(-b * series["t"] / inertia)
    assert np.allclose(w, expected, rtol=2e-5, atol=0)


def test_coulomb_joint_friction_stops_the_wheel_at_a_constant_deceleration(tmp_path):
    # I w' = -Fc tanh(w / w_s): while w >> w_s the deceleration is Fc / I, so w falls linearly
    # and stops at t = I w0 / Fc; smoothing 1e-3 rad/s keeps the tanh within 1e-6 of the sign
    # until w < 7e-3 rad/s.
    Fc, inertia, w0 = 0.05, 0.05, 2.0
    scenario = _wheel_scenario(tmp_path, f"{{enabled: true, coulomb: [{Fc}], viscous: [0.0], smoothing_velocity: 0.001}}",
                               w0, inertia, duration=2.5)
    _, series = run(scenario)
    t, w = series["t"], _joint_rate(series)
    moving = w > 0.05
    assert np.allclose(w[moving], w0 - Fc / inertia * t[moving], rtol=0, atol=1e-4)
    assert abs(w[-1]) < 1e-2  # stopped at t = 2 s and held there by the friction


def test_joint_motors_apply_their_first_order_lag_and_limit_on_the_3d_arm():
    # T tau' = sat(tau_cmd) - tau from tau(0) = 0: tau = sat(tau_cmd) (1 - exp(-t/T)); the wrist
    # asks for more than its limit and gets the limit. The motors are the URDF's actuators.
    # (Small torques: the wrist's inertia about its axis is ~1e-4 kg m^2.)
    T, limit = 0.05, 0.005
    scenario = apply_overrides(load_scenario("bluerov2_heavy_alpha"), [
        "duration=0.5", "disturbances=[]", "current=!ConstantCurrent {velocity_W: [0, 0, 0]}",
        f"joints.motors.time_constant={T}", f"joints.motors.max_torque=[1.0, 1.0, 1.0, {limit}]",
        "open_loop.wrench_B=[0, 0, 0, 0, 0, 0]", "open_loop.joint_torques=[0.02, -0.02, 0.02, 0.01]",
    ])
    _, series = run(scenario)
    assert [str(n) for n in series["actuator_names"]] == ["axis_e", "axis_d", "axis_c", "axis_b"]
    commanded = np.array([0.02, -0.02, 0.02, limit])
    expected = np.outer(1 - np.exp(-series["t"] / T), commanded)
    assert np.allclose(series["joint_torque"], expected, rtol=0, atol=1e-5)  # RK3 at 10 ms on a 50 ms lag: 1.3e-6


def test_the_papers_end_effector_force_and_a_sine_agree_between_the_general_and_the_fast_path():
    # A world force at the tool point, f(t) = f0 + a sin(2 pi f t), and sinusoidal joint
    # torques: the general path applies them as a Python WorldWrench fed by C++ sources and as
    # a generalized force; the planar fast path as its closed form J' f (planar/forces.py).
    # Two independent implementations: every logged series equal.
    entries = ("[!Wrench {body: link2, p_BoQ_B: [0.2, 0, 0], frame: world, wrench: [6, -3, 0, 0, 0, 0], "
               "amplitude: [2, 1, 0, 0, 0, 0], frequency_hz: 0.3}, "
               "!JointTorques {joints: [th1, th2], constant: [0.2, 0.1], amplitude: [0.1, -0.05], frequency_hz: 0.3}]")
    runs = {}
    for water in ("planar_fast", "separate"):
        scenario = apply_overrides(load_scenario("paper"), ["duration=8", f"disturbances={entries}", f"water.implementation={water}"])
        runs[water] = run(scenario, controller="proposed")[1]
    fast, general = runs["planar_fast"], runs["separate"]
    for key in ("q", "v", "thrust", "joint_torque", "tau_ct", "tau_dis_hat"):
        assert np.max(np.abs(fast[key] - general[key])) < 1e-9, key
    # The force is felt: without it the run differs by far more than that.
    quiet = run(apply_overrides(load_scenario("paper"), ["duration=8", "disturbances=[]"]), controller="proposed")[1]
    assert np.max(np.abs(quiet["tau_dis_hat"] - fast["tau_dis_hat"])) > 1.0


@pytest.mark.parametrize("implementation", ["blocks", "fused"])
def test_held_commands_are_latched_at_t0_in_a_3d_run(implementation):
    # Row 0 of a held signal is the command computed from the initial state (the holds are
    # latched, the fused controller writes u_0 at initialization), not zero. Without sensor
    # noise rows 0 and 1 hold the same sample (with noise they differ: the t = 0 sample sees
    # the noise source's first update, which runs before the holds sample).
    scenario = apply_overrides(load_scenario("bluerov2_ideal"), ["duration=0.05", f"controller.implementation={implementation}"])
    _, series = run(scenario, controller="proposed")
    for key in ("tau_ct", "wrench_command_B"):
        assert np.any(series[key][0] != 0.0), key
        assert np.array_equal(series[key][0], series[key][1]), key


def test_the_paper_vehicle_starts_with_its_tool_on_the_path_start():
    # initial.p_WT solves the planar base's x, y: the tool point is at (2.5, 0.5, 0) with the
    # heading and joints as given; the hull's origin follows from the arm's geometry (Lv, L1, L2).
    s = load_scenario("paper")
    sp = scenario_plant(s)
    assert np.allclose(tool_point_W(sp.plant, sp.q0, "end_effector"), [2.5, 0.5, 0.0], atol=1e-12)
    psi, th1, th2 = 0.0, math.pi / 4, -math.pi / 2
    a1, a2 = psi + th1, psi + th1 + th2
    x = 2.5 - (0.4 * math.cos(psi) + 0.3 * math.cos(a1) + 0.2 * math.cos(a2))
    y = 0.5 - (0.4 * math.sin(psi) + 0.3 * math.sin(a1) + 0.2 * math.sin(a2))
    assert np.allclose(sp.q0, [x, y, psi, th1, th2], atol=1e-12)


def test_a_planar_base_refuses_a_start_out_of_its_plane():
    with pytest.raises(Exception, match="initial.p_WBo"):
        scenario_plant(apply_overrides(load_scenario("paper"), ["initial.rpy_WB=[0.1, 0, 0]", "initial.p_WT=[]"]))
    quiet = make_scenario()
    with pytest.raises(Exception, match="initial.p_WT"):
        scenario_plant(apply_overrides(quiet, ["initial.p_WT=[2.5, 0.5, 0.3]"]))
