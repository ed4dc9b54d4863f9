"""The 6-axis pose task on the 3-D BlueROV2 Heavy + arm (issue 11, item 1's option): the tool
point follows the study's path while the tool frame holds its initial orientation.

The task's model terms are tested in test_general_task_model.py (Lambda mu'' + eta = F for
the pose task, its null-space posture); here: its reference, its logged orientation error
against Drake's own axis-angle, the estimator's rate on the real 6-axis Lambda, the closed
loop under ideal conditions, and the scenario and CLI.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from auvms_drake.control.disturbance_estimator import DisturbanceEstimator
from auvms_drake.control.pose_reference import HeldOrientation
from auvms_drake.control.task_axes import task_axes
from auvms_drake.control.trajectory import Trajectory, TrajectoryConfig
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import build_simulation
from auvms_drake.simulation.controller import initial_estimate, sized_controller
from auvms_drake.simulation.metrics import tracking_metrics
from auvms_drake.simulation.plant_model import scenario_plant
from conftest import run

LAWS = ("proposed", "nl-pid", "l-pid")
# Wall clock one `auvms` command may take (its runs included) before the test fails.
CLI_TIMEOUT_S = 300.0


def auvms(*args):
    return subprocess.run([sys.executable, "-m", "auvms_drake.cli", *args], capture_output=True, text=True,
                          timeout=CLI_TIMEOUT_S)


def test_held_orientation_is_the_point_path_with_zero_rotation():
    # The 3-D study's 60 s path (the shipped scenario's controller.trajectory).
    path = Trajectory(load_scenario("bluerov2_heavy_alpha").controller.trajectory, initial_point_W=[0.1, -0.2, -0.4])
    assert path.dimension == 3 and np.ptp([path(t)[0] for t in np.linspace(0.0, 60.0, 61)], axis=0).min() > 0.25
    pose = HeldOrientation(path)
    assert pose.dimension == 6
    for t in (0.0, 3.7, 17.2, 33.0, 59.9, 70.0):
        p, dp, ddp = path(t)
        mu, dmu, ddmu = pose(t)
        np.testing.assert_array_equal(mu, np.r_[p, 0.0, 0.0, 0.0])
        np.testing.assert_array_equal(dmu, np.r_[dp, 0.0, 0.0, 0.0])
        np.testing.assert_array_equal(ddmu, np.r_[ddp, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="3 axes"):
        HeldOrientation(Trajectory(TrajectoryConfig(segments=[]), initial_point_W=[0.0, 0.0]))


def test_pose_initial_estimate_keeps_the_force_axes_draw_and_scales_the_moments():
    pose = load_scenario("bluerov2_pose")
    position = load_scenario("bluerov2_heavy_alpha")
    a, b = initial_estimate(pose, 6), initial_estimate(position, 3)
    np.testing.assert_array_equal(a[:3], b)  # the same seeded stream, force axes first
    r = pose.controller.estimator.orientation_initial_range
    assert 0.0 < np.abs(a[3:]).max() <= r and r < 1e-3


def _model_at_start(scenario):
    sim = build_simulation(scenario, controller="proposed")  # built, not simulated
    ctx = sim.plant.GetMyContextFromRoot(sim.simulator.get_context())
    model = sim.control.model
    terms = model.terms(sim.plant.GetPositions(ctx), sim.plant.GetVelocities(ctx), np.zeros(model.posture.size))
    return sim, terms


def test_pose_estimator_learns_a_constant_wrench_at_its_predicted_rate_on_the_real_task_inertia():
    # The tuning rule of docs/control.md 10.3: with Gamma = [2, 2, 2, 0.002, 0.002, 0.002] every
    # rate of Gamma Lambda^-1 at the start is within h x rate <= 0.5 (forward Euler is stable
    # below 2; Gamma = 2 on the orientation axes would put the wrist roll at ~400). Then, on
    # the nominal task dynamics Lambda mu'' + eta = tau_ct + F, the estimate error is
    # (I - h Gamma Lambda^-1)^k e0 at sample k, i.e. within O(h) of expm(-Gamma Lambda^-1 t).
    scenario = load_scenario("bluerov2_pose")
    h, gamma = scenario.controller.period, np.array(scenario.controller.Gamma)
    _, terms = _model_at_start(scenario)
    L, eta = terms.Lambda, terms.eta
    A = np.diag(gamma) @ np.linalg.inv(L)
    rates = np.linalg.eigvals(A)
    assert np.all(np.abs(rates.imag) < 1e-9 * np.abs(rates).max()) and np.all(rates.real > 0)
    assert h * rates.real.max() <= 0.5, rates.real
    F = np.array([0.4, -0.3, 0.6, 0.01, -0.02, 0.005])  # N and N m at the tool
    tau_ct = np.array([1.0, 0.5, -2.0, 0.02, 0.01, -0.01])
    b = DiagramBuilder()
    est = b.AddSystem(DisturbanceEstimator(scenario.controller.estimator, gamma, h, np.zeros(6)))
    accel = b.AddSystem(ConstantVectorSource(np.linalg.solve(L, tau_ct + F - eta)))
    mu_dot = b.AddSystem(Integrator(6))
    b.Connect(accel.get_output_port(), mu_dot.get_input_port())
    for name, value in {"tau_ct": tau_ct, "feedback": np.zeros(6), "task_inertia": L.ravel(), "task_bias": eta}.items():
        b.Connect(b.AddSystem(ConstantVectorSource(np.asarray(value, dtype=float))).get_output_port(), est.GetInputPort(name))
    b.Connect(mu_dot.get_output_port(), est.GetInputPort("mu_dot"))
    sim = Simulator(b.Build())
    sim.Initialize()
    out, context = est.GetOutputPort("tau_dis_hat"), sim.get_context()
    e0 = F.copy()
    step = np.eye(6) - h * A
    for k in (10, 100, 3000):
        sim.AdvanceTo(k * h)
        got = out.Eval(est.GetMyContextFromRoot(context))
        np.testing.assert_allclose(F - got, np.linalg.matrix_power(step, k) @ e0, atol=1e-9)
    # After 30 s it has learned the wrench (the slowest rate, ~0.09/s, leaves ~6 %).
    assert np.linalg.norm(F - got) < 0.1 * np.linalg.norm(e0)


def _orientation_error_by_drake(scenario, q):
    """phi_W = R_WD angle-axis(R_WD' R_WT) with R_WD = R_WT(q(0)), by Drake's RotationMatrix."""
    plant = scenario_plant(scenario).plant
    tool = plant.GetFrameByName(scenario.model.tool_frame)
    ctx = plant.CreateDefaultContext()

    def R_WT(qk):
        plant.SetPositions(ctx, qk)
        return tool.CalcPoseInWorld(ctx).rotation()

    R_WD = R_WT(q[0])
    out = []
    for qk in q:
        aa = (R_WD.inverse() @ R_WT(qk)).ToAngleAxis()
        out.append(R_WD.matrix() @ (aa.angle() * aa.axis()))
    return np.array(out)


@pytest.mark.parametrize("law", LAWS)
def test_pose_task_under_ideal_conditions(law):
    # bluerov2_pose_ideal (exact model, no noise, no disturbance, still water) over the path's
    # first 25 s: a hold, the 0.6 m step, the level arc and the start of the helix.
    scenario = apply_overrides(load_scenario("bluerov2_pose_ideal"), ["duration=25"])
    _, series = run(scenario, controller=law, budget_s=180.0)
    after = tracking_metrics(series, after=5.0)  # simulate_run's tracking_after_5s
    assert list(after) == ["x", "y", "z", "rx", "ry", "rz"]
    # Every law: the paper's criterion on the tool point.
    assert max(after[a]["max_error"] for a in "xyz") < 0.01, after
    # The logged orientation is Drake's axis-angle from the initial tool orientation.
    rows = slice(0, None, 250)
    np.testing.assert_allclose(series["ee"][rows, 3:], _orientation_error_by_drake(scenario, series["q"][rows]), atol=1e-12)
    np.testing.assert_array_equal(series["ee_desired"][:, 3:], 0.0)
    # The tool point moved with the vehicle under it: 0.6 m in x.
    assert np.ptp(series["ee"][:, 0]) > 0.55 and np.ptp(series["p_WBo"][:, 0]) > 0.4
    if law != "l-pid":
        # The model-based laws hold the orientation within 0.01 rad (measured 1.1 / 4.3 mrad),
        # and the arm stays near its nominal posture (0.57 rad; 3 rad without the vehicle
        # carrying the posture's tool-point motion: general_task.py).
        assert max(after[a]["max_error"] for a in ("rx", "ry", "rz")) < 0.01, after
        assert np.abs(series["q"][:, 7:] - series["q"][0, 7:]).max() < 1.0
        assert np.abs(series["rpy_WB"]).max() < 0.05


def test_cli_runs_the_pose_task_and_names_its_axes(tmp_path):
    out = tmp_path / "run"
    r = auvms("run", "--scenario", "bluerov2_pose", "--controller", "proposed", "--duration", "0.3", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert (out / "recording.html").stat().st_size > 0  # the desired path: the 6-axis reference's point
    assert "rx" in r.stdout and "mrad" in r.stdout
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics["tracking"]) == {"x", "y", "z", "rx", "ry", "rz"}
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"tool_desired_x_m", "tool_desired_rx_rad", "task_force_rz_Nm", "feedback_ry_rad_per_s",
            "disturbance_estimate_rx_Nm", "task_force_z_N"} <= set(header)


def test_pose_task_with_position_gains_is_one_line_error(tmp_path):
    # Gains written per position axis (three values) do not fit the pose task's six axes.
    # (The shipped file's single values stand for every axis of either task.)
    r = auvms("run", "--scenario", "bluerov2_heavy_alpha", "--controller", "proposed", "--set", "controller.Kc=[5, 5, 5]",
              "--set", "controller.task=pose", "--duration", "0.1", "--no-recording", "--out", str(tmp_path / "x"))
    assert r.returncode == 2
    assert "'controller.Kc' = [5.0, 5.0, 5.0]: expected 1 or 6 values (one per task axis: x, y, z, rx, ry, rz)" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "x").exists()
    r = auvms("run", "--scenario", "bluerov2_heavy_alpha", "--set", "controller.task=wrench", "--duration", "0.1",
              "--no-recording", "--out", str(tmp_path / "y"))
    assert r.returncode == 2 and "'controller.task' = 'wrench': use one of position, pose" in r.stderr, r.stderr


POSE_AXES, POSITION_AXES = task_axes("pose", "floating"), task_axes("position", "floating")


def test_one_number_fills_one_gain_per_axis_of_the_task():
    # One number is a one-value list, which stands for every axis of whichever task runs
    # (simulation/controller.sized_controller fills it: six on the pose task, three on the
    # position task).
    from auvms_drake.studies.sweep import parse_param

    pose, position = load_scenario("bluerov2_pose"), load_scenario("bluerov2_heavy_alpha")
    assert list(POSE_AXES) == ["x", "y", "z", "rx", "ry", "rz"] and list(POSITION_AXES) == ["x", "y", "z"]
    on_pose = apply_overrides(pose, ["controller.Kc=4"]).controller
    on_position = apply_overrides(position, ["controller.Kc=4"]).controller
    assert on_pose.Kc == on_position.Kc == [4.0]
    assert sized_controller(on_pose, POSE_AXES).Kc == [4.0] * 6
    assert sized_controller(on_position, POSITION_AXES).Kc == [4.0] * 3
    values = parse_param("controller.Gamma=1,3", pose)[1]
    assert values == [[1.0], [3.0]]
    for value, expected in zip(values, (1.0, 3.0)):
        pose.controller.Gamma = value
        assert sized_controller(pose.controller, POSE_AXES).Gamma == [expected] * 6


def test_a_pose_scenario_file_fills_six_gains_from_one_number(tmp_path):
    path = tmp_path / "pose.yaml"
    path.write_text("extends: bluerov2_heavy_alpha\ncontroller:\n  task: pose\n  Kc: 4\n  Lambda: 2\n"
                    "  Gamma: [2, 2, 2, 0.002, 0.002, 0.002]\n"
                    "  fuzzy: {Ke: 10, Kd: 3, K1: 0.3, K2: 0.9}\n  nlpid: {KP: 3, KI: 4, KD: 1}\n  lpid: {KP: 1, KI: 1, KD: 0.1}\n")
    c = sized_controller(load_scenario(str(path)).controller, POSE_AXES)
    assert c.Kc == [4.0] * 6 and c.Lambda == [2.0] * 6 and c.fuzzy.Kd == [3.0] * 6 and c.lpid.KD == [0.1] * 6
    assert c.Gamma == [2.0, 2.0, 2.0, 0.002, 0.002, 0.002]


@pytest.mark.parametrize("value", ["[1]", "{a: 1}"])
def test_a_task_that_is_not_a_name_is_one_line_error(tmp_path, value):
    r = auvms("run", "--scenario", "bluerov2_pose", "--set", f"controller.task={value}", "--duration", "0.1",
              "--no-recording", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "scenario key 'controller.task'" in r.stderr and "expected str" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_batch_norms_keep_metres_and_radians_apart():
    from auvms_drake.studies.batch import ORIENTATION, error_norm_metrics

    t = np.linspace(0.0, 2.0, 201)
    desired = np.zeros((t.size, 6))
    actual = np.tile([0.3, 0.0, -0.4, 0.02, 0.0, 0.0], (t.size, 1))  # 0.5 m and 0.02 rad off
    series = {"t": t, "ee_desired": desired, "ee": actual}
    point, orientation = error_norm_metrics(series), error_norm_metrics(series, columns=ORIENTATION)
    assert point["max_error"] == pytest.approx(0.5) and point["rms"] == pytest.approx(0.5)
    assert point["l2"] == pytest.approx(0.5 * np.sqrt(2.0))
    assert orientation["rms"] == pytest.approx(0.02)
    planar = {"t": t, "ee_desired": desired[:, :2], "ee": actual[:, :2]}
    assert error_norm_metrics(planar)["max_error"] == pytest.approx(0.3)


def test_table2_and_montecarlo_on_the_pose_task_print_mrad_and_an_orientation_norm(tmp_path):
    r = auvms("table2", "--scenario", "bluerov2_pose", "--duration", "0.3", "--out", str(tmp_path / "t2"))
    assert r.returncode == 0, r.stderr
    assert "rx: ME" in r.stdout and "mrad" in r.stdout
    md = (tmp_path / "t2" / "table2.md").read_text()
    assert "(mm; rx, ry, rz: mrad)" in md and "rz ME" in md
    # The CSV names each row's unit: m on the point's axes, rad on the orientation's (x s^0.5 for L2).
    import csv

    with open(tmp_path / "t2" / "table2.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["controller", "axis", "metric", "whole_run", "after_5s", "paper", "unit"]
    units = {(row["axis"], row["metric"]): row["unit"] for row in rows}
    assert units[("x", "max_error")] == "m" and units[("rz", "rms")] == "rad"
    assert units[("z", "l2")] == "m s^0.5" and units[("rx", "l2")] == "rad s^0.5"
    assert {row["axis"] for row in rows} == {"x", "y", "z", "rx", "ry", "rz"} and len(rows) == 3 * 6 * 3
    r = auvms("montecarlo", "--scenario", "bluerov2_pose", "--runs", "1", "--controllers", "proposed", "--duration", "0.3",
              "--out", str(tmp_path / "mc"))
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "mc" / "montecarlo.md").read_text()
    assert "mm (rx, ry, rz, ‖φ‖: mrad)" in md and "| ‖φ‖ RMS |" in md
    rows = [line.split(" |")[0] for line in md.splitlines() if line.startswith("| ")]
    assert rows.index("| x ME") < rows.index("| rx ME")  # the task's order, not JSON's sorted one
