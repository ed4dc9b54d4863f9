"""The shipped 3-D AUVMS from the command line: outputs sized and named by the plant, the CSV
against the npz, bit-identical reruns, analytic checks through the CLI path, bad input in one
line, and the recording's bodies.

Independent references: the plant's own names and sizes (built here from the model, not
read from the outputs), the terminal surge speed solving X_u u + X_|u|u |u| u = F by the
quadratic formula, the first-order thrust lag f (1 - exp(-t/T)), and the equilibrium of a
neutral, trimmed vehicle with nothing acting on it. Every run, the CLI's included, advances
within a wall-clock budget and fails the test instead of hanging.
"""

from __future__ import annotations

import base64
import json
import math
import re
import time

import msgpack
import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import EventStatus

from auvms_drake.cli import main
from auvms_drake.errors import SimulationDiverged
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation import build
from auvms_drake.simulation.plant_model import add_model
from auvms_drake.vehicles import bluerov2_heavy as rov
from conftest import BudgetExceeded, run

SCENARIO = "bluerov2_heavy_alpha"
# Wall clock one CLI run may take before it is stopped and the test failed (instead of hanging).
CLI_BUDGET_S = 120.0
_BUDGET_TEXT = "wall-clock budget exceeded"


def _advance_within_budget(sim, duration):
    """simulation.build.advance (the CLI's, with its divergence report) under a wall-clock
    budget: a run that takes longer than CLI_BUDGET_S fails the test with BudgetExceeded."""
    simulator = sim.simulator
    deadline = time.perf_counter() + CLI_BUDGET_S
    divergence = simulator.get_monitor()

    def monitor(context):
        status = divergence(context) if divergence is not None else EventStatus.Succeeded()
        if status.severity() == EventStatus.Severity.kFailed:
            return status
        if time.perf_counter() > deadline:
            return EventStatus.Failed(None, _BUDGET_TEXT)
        return status

    simulator.set_monitor(monitor)
    try:
        return build.advance(sim, duration)
    except (SimulationDiverged, RuntimeError) as e:  # the monitor can stop Initialize too
        if _BUDGET_TEXT in str(e):
            raise BudgetExceeded(f"the CLI's run took more than {CLI_BUDGET_S:g} s of wall clock ({e})") from None
        raise


@pytest.fixture(scope="module", autouse=True)
def _cli_runs_within_a_budget():
    """Every run `main` makes in this module advances under the budget (simulation/run.py's advance)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr("auvms_drake.simulation.run.advance", _advance_within_budget)
        yield


def _run(tmp_path, name, *args):
    out = tmp_path / name
    code = main(["run", "--out", str(out), *args])
    assert code == 0
    return out


@pytest.fixture(scope="module")
def shipped_run(tmp_path_factory):
    """One 2 s open-loop run of the shipped scenario through the CLI, every output written."""
    tmp = tmp_path_factory.mktemp("shipped")
    out = tmp / "run"
    assert main(["run", "--scenario", SCENARIO, "--controller", "none", "--duration", "2", "--out", str(out)]) == 0
    return out


def _plant():
    plant = MultibodyPlant(0.0)
    add_model(plant, load_scenario(SCENARIO).model)
    plant.Finalize()
    return plant


def test_run_writes_every_output_sized_and_named_by_the_plant(shipped_run):
    out = shipped_run
    for name in ("timeseries.npz", "timeseries.csv", "metrics.json", "scenario.yaml", "recording.html",
                 "diagram.dot", "overview.dot", "fig_vehicle_pose.png", "fig_body_velocity.png", "fig_joints.png",
                 "fig_actuators.png", "fig_path.png"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    plant = _plant()
    nq, nv, na = plant.num_positions(), plant.num_velocities(), plant.num_actuators()
    assert (nq, nv, na) == (11, 10, 4)
    data = np.load(out / "timeseries.npz")
    rows = round(2.0 / load_scenario(SCENARIO).log_period) + 1
    shapes = {"t": (rows,), "q": (rows, nq), "v": (rows, nv), "q_measured": (rows, nq), "v_measured": (rows, nv),
              "p_WBo": (rows, 3), "rpy_WB": (rows, 3), "nu_B": (rows, 6), "p_WT": (rows, 3), "thrust": (rows, 8),
              "thrust_command": (rows, 8), "saturation_scale": (rows,), "joint_torque": (rows, na), "current": (rows, 3)}
    for key, shape in shapes.items():
        assert data[key].shape == shape, key
    assert list(data["q_names"]) == list(plant.GetPositionNames(add_model_instance_prefix=False))
    assert list(data["v_names"]) == list(plant.GetVelocityNames(add_model_instance_prefix=False))
    assert list(data["thruster_names"]) == [name for name, _, _ in rov.THRUSTER_TABLE]
    # the motors are named by the joints they drive (the actuators' joints, in actuator order)
    assert list(data["actuator_names"]) == [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()]
    assert list(data["joint_q_names"]) == [f"{j}_q" for j in rov.ARM_JOINTS]
    np.testing.assert_array_equal(data["thrust_max_forward"], [rov.T200_MAX_FORWARD] * 8)
    assert str(data["base_kind"]) == "floating"

    # The derived arrays from the state itself: Bo and R_WB from the quaternion slots of q.
    q = data["q"]
    np.testing.assert_allclose(data["p_WBo"], q[:, 4:7], atol=1e-15)
    w, x, y, z = (q[:, k] / np.linalg.norm(q[:, :4], axis=1) for k in range(4))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    np.testing.assert_allclose(data["rpy_WB"][:, 0], roll, atol=1e-12)
    np.testing.assert_allclose(data["rpy_WB"][:, 2], yaw, atol=1e-12)
    assert np.ptp(data["p_WBo"][:, 0]) > 0.3  # the default 20 N surge moved it
    # nu_B = [R_BW v_WBo; R_BW w_WB], R_WB from the unit quaternion (Hamilton, [w, x, y, z])
    R_WB = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)
    v = data["v"]
    np.testing.assert_allclose(data["nu_B"][:, :3], np.einsum("nji,nj->ni", R_WB, v[:, 3:6]), atol=1e-12)
    np.testing.assert_allclose(data["nu_B"][:, 3:], np.einsum("nji,nj->ni", R_WB, v[:, 0:3]), atol=1e-12)
    assert np.abs(data["rpy_WB"][:, 2]).max() > 0.02  # it turned, so the rotation matters

    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["controller"] == "none" and "tracking" not in metrics
    assert metrics["q_names"] == list(data["q_names"]) and len(metrics["final_q"]) == nq
    assert len(metrics["max_abs_thrust"]) == 8 and len(metrics["max_abs_joint_torque"]) == na
    assert set(metrics["units"]) == set(metrics) - {"units"}
    assert "unstated" not in metrics["units"].values()
    assert load_scenario(str(out / "scenario.yaml")).name == SCENARIO


def test_csv_round_trips_the_npz(shipped_run):
    data = np.load(shipped_run / "timeseries.npz")
    with open(shipped_run / "timeseries.csv") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(shipped_run / "timeseries.csv", delimiter=",", skiprows=1)
    assert table.shape == (len(data["t"]), len(header)) and len(set(header)) == len(header)
    # The columns are named from the npz's own name arrays, units last.
    expected = ["t_s"]
    expected += [f"{n}_{u}" for n, u in zip(data["q_names"], data["q_units"])]
    expected += [f"{n}_rate_{u}" for n, u in zip(data["v_names"], data["v_units"])]
    assert header[:len(expected)] == expected
    for name in ("bluerov2_x_m", "bluerov2_qw_unitless", "axis_e_q_rad", "bluerov2_wz_rate_rad_per_s",
                 "bluerov2_vx_rate_m_per_s", "axis_b_w_rate_meas_rad_per_s", "vehicle_yaw_rad", "u_m_per_s", "tool_z_m",
                 "t8_rear_left_vertical_N", "t1_front_right_command_N", "axis_c_Nm", "current_z_m_per_s",
                 "saturation_scale_unitless"):
        assert name in header, name
    # Every time series of the npz, column by column, to the CSV's 9 significant digits.
    col = 0
    for key in ("t", "q", "v", "q_measured", "v_measured", "p_WBo", "rpy_WB", "nu_B", "p_WT", "thrust",
                "thrust_command", "saturation_scale", "joint_torque", "current"):
        block = data[key].reshape(len(data["t"]), -1)
        np.testing.assert_allclose(table[:, col:col + block.shape[1]], block, rtol=5e-9, atol=1e-300, err_msg=key)
        col += block.shape[1]
    assert col == len(header)


def test_same_scenario_and_seed_give_bit_identical_series(shipped_run, tmp_path):
    # The run's own scenario.yaml, rerun: same numbers bit for bit (noise, current, all).
    again = _run(tmp_path, "again", "--scenario", str(shipped_run / "scenario.yaml"), "--controller", "none", "--no-recording")
    first, second = np.load(shipped_run / "timeseries.npz"), np.load(again / "timeseries.npz")
    assert set(first.files) == set(second.files)
    for key in first.files:
        assert first[key].dtype == second[key].dtype and np.array_equal(first[key], second[key]), key
    other = np.load(_run(tmp_path, "seed1", "--scenario", SCENARIO, "--controller", "none", "--duration", "2", "--seed", "1",
                         "--no-recording")
                    / "timeseries.npz")
    assert not np.array_equal(first["q_measured"], other["q_measured"])  # another seed, other noise
    assert not np.array_equal(first["current"], other["current"])  # and another Gauss-Markov current


def test_recording_holds_the_models_bodies_posed_from_the_log(shipped_run):
    page = (shipped_run / "recording.html").read_text()
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"', page)
    commands = [msgpack.unpackb(base64.b64decode(b), raw=False, strict_map_key=False) for b in blobs]
    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    for body in (rov.VEHICLE_BODY, *rov.ARM_BODIES):
        assert any(f"/{rov.MODEL_NAME}/{body}/" in path for path in objects), body
    animation = next(c for c in commands if c["type"] == "set_animation")

    def track(path_end, prop):
        for entry in animation["animations"]:
            if entry["path"].endswith(path_end):
                for t in entry["clip"]["tracks"]:
                    if t["name"] == prop:
                        return {k["time"]: k["value"] for k in t["keys"]}
        raise AssertionError(f"no {prop} track for {path_end}")

    data = np.load(shipped_run / "timeseries.npz")
    stride = round(1.0 / (animation["animations"][0]["clip"]["fps"] * load_scenario(SCENARIO).log_period))
    position = track(f"/{rov.MODEL_NAME}/{rov.VEHICLE_BODY}", ".position")
    frames = sorted(position)
    assert len(frames) == len(data["t"][::stride])
    np.testing.assert_allclose([position[k] for k in frames], data["p_WBo"][::stride], atol=1e-9)
    quaternion = track(f"/{rov.MODEL_NAME}/{rov.VEHICLE_BODY}", ".quaternion")  # three.js [x, y, z, w]
    q = data["q"][::stride]
    np.testing.assert_allclose([quaternion[k] for k in frames], np.column_stack([q[:, 1:4], q[:, 0]]), atol=1e-9)
    # one thrust arrow per thruster: its shaft 1.5 vehicle sizes (twice the farthest thruster's
    # distance from Bo) long at the run's largest |thrust|, per N of its logged thrust (held
    # between changes)
    from auvms_drake.report.recording import THRUST_PEAK_SIZES

    size = 2 * max(math.dist(p, (0, 0, 0)) for _, p, _ in rov.THRUSTER_TABLE)
    m_per_n = THRUST_PEAK_SIZES * size / np.max(np.abs(data["thrust"]))
    for i, (name, _, _) in enumerate(rov.THRUSTER_TABLE):
        keys = track(f"thrust {name} (orange, 1 m = {1 / m_per_n:.3g} N)/arrow/shaft", ".scale")
        last = frames[-1]
        held = keys[max(f for f in keys if f <= last)]
        expected = m_per_n * data["thrust"][last * stride, i]
        assert held[2] == pytest.approx(expected if abs(expected) >= 1e-3 else 1e-4, abs=6e-5)
    assert "<title>auvms none on bluerov2_heavy_alpha:" in page and 'id="auvms-legend"' in page


def test_trimmed_vehicle_with_nothing_acting_does_not_move(tmp_path):
    # Thrusters off, no disturbance, still water: the arm hangs at its rest, the trim float
    # makes the whole system neutral with no roll/pitch moment, so nothing may move.
    # Anywhere, at any heading (the trim is sized with the vehicle level).
    out = _run(tmp_path, "rest", "--scenario", SCENARIO, "--controller", "none", "--duration", "3", "--no-recording",
               "--set", "open_loop.wrench_B=0", "--set", "disturbances=[]",
               "--set", "current=!ConstantCurrent {velocity_W: 0}",
               "--set", "initial.p_WBo=[1.5, -2, -3]", "--set", "initial.rpy_WB=[0, 0, 2.5]")
    data = np.load(out / "timeseries.npz")
    np.testing.assert_allclose(data["p_WBo"][0], [1.5, -2, -3], atol=1e-15)
    np.testing.assert_allclose(data["rpy_WB"][0], [0, 0, 2.5], atol=1e-12)
    np.testing.assert_allclose(data["q"][0, 7:], rov.HANGING_ARM_POSITIONS, atol=1e-15)
    assert np.abs(data["v"]).max() < 1e-9
    assert np.abs(data["q"] - data["q"][0]).max() < 1e-9
    assert np.abs(data["thrust"]).max() == 0.0


_HULL_URDF = """<?xml version="1.0"?>
<robot name="hull_only">
  <link name="hull">
    <inertial><mass value="{m}"/><inertia ixx="0.26" iyy="0.23" izz="0.37" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><box size="0.45 0.3 0.25"/></geometry></visual>
  </link>
</robot>
"""


def _hull_scenario(tmp_path, command: str) -> str:
    """A single neutral body (CB = CG), two surge thrusters, still water, no disturbance."""
    m, rho = 13.5, 1000.0
    (tmp_path / "hull.urdf").write_text(_HULL_URDF.format(m=m))
    text = f"""
name: hull_surge
duration: 8.0
model: {{file: {tmp_path / 'hull.urdf'}, vehicle_body: hull}}
water:
  density: {rho}
  bodies:
  - !Coefficients {{body: hull, volume: {m / rho}, added_mass: [6.36, 7.12, 18.68, 0.189, 0.135, 0.222],
     linear_damping: [13.7, 0, 33, 0, 0.8, 0], quadratic_damping: [141, 217, 190, 1.19, 0.47, 1.5]}}
thrusters:
  units:
  - {{name: port, body: hull, p_BoT_B: [-0.2, 0.1, 0], axis_B: [1, 0, 0], max_forward: 50, max_reverse: 40, time_constant: 0.1}}
  - {{name: starboard, body: hull, p_BoT_B: [-0.2, -0.1, 0], axis_B: [1, 0, 0], max_forward: 50, max_reverse: 40, time_constant: 0.1}}
current: !ConstantCurrent {{velocity_W: [0, 0, 0]}}
disturbances: []
open_loop: {command}
initial: {{twist_B: [0.8, 0, 0, 0, 0, 0]}}
# 10 ms steps and samples: the lag's step response below is checked to 5e-4 N, the RK3 error
# at 10 ms. The sensors as the shipped vehicle's (they change no force here).
log_period: 0.01
sensors: {{dynamics_enabled: true, noise_enabled: true, sample_period: 0.01}}
simulator: {{integration_scheme: runge_kutta3, max_step_size: 0.01, use_error_control: false}}
"""
    path = tmp_path / "hull.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("command", [
    "{thruster_command: wrench, wrench_B: [40, 0, 0, 0, 0, 0]}",
    "{thruster_command: thrust, thrust: [20, 20]}",
])
def test_constant_surge_force_reaches_the_terminal_speed_of_the_damping_law(tmp_path, command):
    # The run the CLI makes (simulation.build_simulation, open loop), advanced within a 60 s
    # budget (conftest.run): a damping law of the wrong sign runs away and fails instead of
    # hanging. Its outputs are written by the CLI's writer (report/run_report.write_run).
    from auvms_drake.report.run_report import write_run
    from auvms_drake.simulation.metrics import run_metrics

    scenario = load_scenario(_hull_scenario(tmp_path, command))
    start = time.perf_counter()
    sim, series = run(scenario, controller="none", budget_s=60.0)
    metrics = {**run_metrics(series, time.perf_counter() - start, scenario.duration), "controller": "none"}
    out = tmp_path / "surge"
    out.mkdir()
    write_run(out, sim, series, metrics, record=False)
    data = np.load(out / "timeseries.npz")
    # sizes from this plant: 7 positions, 6 velocities, 2 thrusters, no actuators, no tool
    assert data["q"].shape[1] == 7 and data["v"].shape[1] == 6 and data["thrust"].shape[1] == 2
    assert "joint_torque" not in data.files and "p_WT" not in data.files
    assert not (out / "fig_joints.png").exists() and (out / "fig_actuators.png").is_file()
    F, Xu, Xuu = 40.0, 13.7, 141.0
    u_terminal = (-Xu + math.sqrt(Xu * Xu + 4 * Xuu * F)) / (2 * Xuu)  # X_u u + X_|u|u |u| u = F
    nu = data["nu_B"]
    np.testing.assert_array_equal(nu[0], [0.8, 0, 0, 0, 0, 0])  # the initial body velocity
    assert nu[-1, 0] == pytest.approx(u_terminal, rel=1e-9)
    assert np.abs(nu[:, 1:]).max() < 1e-12  # a pure surge force: no sway, heave or turning
    # each thruster's delivered thrust is the first-order lag of its 20 N command (to the
    # fixed 10 ms RK3 step's truncation on a 0.1 s lag: 3.3e-4 N at most, measured)
    t = data["t"]
    np.testing.assert_allclose(data["thrust"], np.outer(20.0 * (1 - np.exp(-t / 0.1)), [1, 1]), atol=5e-4)
    # the position is the integral of u: x(T) = integral of the logged u (trapezoid, 10 ms)
    assert data["p_WBo"][-1, 0] == pytest.approx(np.trapezoid(nu[:, 0], t), rel=1e-4)


BASE = "extends: bluerov2_heavy_alpha\n"


@pytest.mark.parametrize("yaml_text, args, key", [
    (BASE + "thrusters: {unitz: []}\n", [], "thrusters.unitz"),
    (BASE + "water: {density: -1}\n", [], "water.density"),
    (BASE + "current: !GaussMarkovCurrent {mean_W: [.nan, 0, 0]}\n", [], "current.mean_W[0]"),
    (BASE + "disturbances: [!Wrench {body: bluerov2, wrench: [1, 2]}]\n", [], "disturbances[0].wrench"),
    (BASE + "open_loop: {thruster_command: thrust, thrust: [1, 2]}\n", [], "open_loop.thrust"),
    (BASE + "open_loop: {joint_torques: [1, 2, 3]}\n", [], "open_loop.joint_torques"),
    (BASE + "initial: {joint_positions: [0, 0]}\n", [], "initial.joint_positions"),
    (BASE + "model: {file: /no/such/model.urdf}\n", [], "model.file"),
    (BASE + "water: {bodies: [{body: nope, volume: 0.01}]}\n", [], "water.bodies[0].body"),
    (BASE + "model: {tool_frame: gripper}\n", [], "model.tool_frame"),
    (BASE + "controller: {Gamma: [1, 2]}\n", ["--controller", "proposed"], "controller.Gamma"),
    (BASE + "controller: {trajectory: {segments: [{kind: spiral}]}}\n", ["--controller", "proposed"],
     "controller.trajectory.segments[0]"),
    (BASE, ["--set", "sensors.time_constant_q=-1"], "sensors.time_constant_q"),
    # A 3-D file of release 0.1 (scenario/legacy.py): its values checked as before, named by
    # this release's keys where they moved.
    ("kind: vehicle3d\nwater: {density: -1}\n", [], "water.density"),
    ("kind: vehicle3d\ncurrent: {mean_W: [.nan, 0, 0]}\n", [], "current.mean_W[0]"),
    ("kind: vehicle3d\ndisturbance: {wrench: [1, 2]}\n", [], "disturbances[0].wrench"),
    ("kind: vehicle3d\nmodel: {joint_effort_limits: [1, 2]}\n", [], "joints.motors.max_torque"),
    ("kind: vehicle4d\n", [], "kind"),
])
def test_bad_input_is_one_line_with_status_2_and_writes_nothing(tmp_path, capsys, yaml_text, args, key):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml_text)
    out = tmp_path / "out"
    controller = [] if "--controller" in args else ["--controller", "none"]  # as the 3-D default of 0.1
    assert main(["run", "--scenario", str(path), "--out", str(out), "--duration", "1", *controller, *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and "Traceback" not in err[0], err
    assert not out.exists()


def test_study_commands_refuse_a_key_of_the_old_planar_schema_on_a_3d_scenario_in_one_line(tmp_path, capsys):
    # table2, sweep and montecarlo run on a 3-D scenario (tests/test_vehicle_closed_loop.py);
    # a key of release 0.1's planar schema named for one is refused before anything runs or
    # is written.
    for command in (["table2", "--set", "control_period=0.02"], ["sweep", "--param", "controller.null_space.kp=1,2"]):
        assert main([*command, "--scenario", SCENARIO, "--out", str(tmp_path / "o")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and ("control_period" in err[0] or "null_space" in err[0]), err
    assert not (tmp_path / "o").exists()


def test_scenario_list_and_show(capsys, tmp_path):
    assert main(["scenario", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.split() == [SCENARIO, "bluerov2_heavy_alpha.urdf,", "60", "s"] for line in lines)
    assert any(line.split() == ["paper", "auvms_planar.urdf,", "180", "s"] for line in lines)
    assert main(["scenario", "show", SCENARIO, "--set", "current.stddev=0.01"]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"name: {SCENARIO}\n") and "stddev: [0.01, 0.01, 0.01]" in text
    assert "t8_rear_left_vertical" in text and "!Cylinder" in text and "!GaussMarkovCurrent" in text
    # What it prints is the scenario: it loads back with the override in it.
    (tmp_path / "shown.yaml").write_text(text)
    shown = load_scenario(str(tmp_path / "shown.yaml"))
    assert shown.current.stddev == [0.01] * 3 and shown.thrusters == load_scenario(SCENARIO).thrusters


def test_diverging_3d_run_names_the_time_exits_1_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", "--scenario", SCENARIO, "--controller", "none", "--duration", "2", "--out", str(out),
                 "--set", "joints.motors.max_torque=[]", "--set", "open_loop.joint_torques=[1e6, 0, 0, 0]"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and "diverged at t =" in err[0]
    assert not out.exists()


def test_the_shipped_scenario_from_python_is_the_cli_run_bit_for_bit(shipped_run):
    # Wiring, not physics: the CLI's run of the shipped scenario (its --duration and
    # --controller none) and the same scenario built and run from Python
    # (simulation.build_simulation, within a budget) are one run. (Release 0.1 compared the
    # scenario with a second, hand-written builder, vehicle/open_loop.py; this release has one
    # pipeline and the open-loop options are scenario overrides.)
    from auvms_drake.scenario import apply_overrides

    shipped = load_scenario(SCENARIO)
    _, series = run(apply_overrides(shipped, ["duration=2.0"]), 2.0, controller="none", budget_s=60.0)
    data = np.load(shipped_run / "timeseries.npz")
    x = np.hstack([data["q"], data["v"]])
    assert np.array_equal(x, np.hstack([series["q"], series["v"]]))
    for key in ("q_measured", "thrust", "joint_torque", "current"):
        assert np.array_equal(data[key], series[key]), key
    assert np.ptp(x[:, 4]) > 0.3
