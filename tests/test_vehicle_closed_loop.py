"""The paper's three laws on the 3-D BlueROV2 Heavy + arm (issue 11), from Python and the CLI.

The physics of the blocks is tested where they are defined (test_general_task_model.py,
test_control_any_dimension.py, test_trajectory3d.py); here: the closed loop does what the
paper asks of a tuned controller under ideal conditions, is reproducible, and every command
that runs a planar study runs a 3-D one.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation.metrics import tracking_metrics
from conftest import run

LAWS = ("proposed", "nl-pid", "l-pid")
# Wall clock one `auvms` command may take (its runs included) before the test fails.
CLI_TIMEOUT_S = 300.0


def auvms(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "auvms_drake.cli", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=CLI_TIMEOUT_S)


def closed_loop_run(scenario, law, budget_s=120.0):
    """(sim, series, metrics) of simulation.simulate_run, the run advanced within a wall-clock
    budget (conftest.run); metrics: the tracking errors per task axis, over the run and from
    t = 5 s on."""
    sim, series = run(scenario, controller=law, budget_s=budget_s)
    metrics = {"tracking": tracking_metrics(series)}
    if series["t"][-1] >= 5.0:
        metrics["tracking_after_5s"] = tracking_metrics(series, after=5.0)
    return sim, series, metrics


@pytest.mark.parametrize("law", LAWS)
def test_every_law_keeps_the_tool_within_1_cm_after_5_s_under_ideal_conditions(law):
    # The paper's tuning criterion, on the 3-D path's first 25 s (a hold, a 0.6 m step, a
    # level arc and the start of the descending one) with an exact model, no noise, no
    # disturbance and still water (scenario bluerov2_ideal).
    scenario = apply_overrides(load_scenario("bluerov2_ideal"), ["duration=25"])
    _, series, metrics = closed_loop_run(scenario, law)
    after = metrics["tracking_after_5s"]
    assert list(after) == ["x", "y", "z"]
    worst = max(axis["max_error"] for axis in after.values())
    assert worst < 0.01, after
    # The tool really moved along the path (not a path that stays put): 0.6 m in x.
    assert np.ptp(series["ee_desired"][:, 0]) > 0.55 and np.ptp(series["ee"][:, 0]) > 0.55


def test_the_desired_path_starts_at_the_tool_and_the_logged_error_is_its_difference():
    scenario = apply_overrides(load_scenario("bluerov2_heavy_alpha"), ["duration=1"])
    _, series, metrics = closed_loop_run(scenario, "proposed")
    np.testing.assert_allclose(series["ee_desired"][0], series["p_WT"][0], atol=1e-12)
    e = series["ee_desired"] - series["ee"]
    assert metrics["tracking"]["z"]["max_error"] == pytest.approx(np.abs(e[:, 2]).max(), rel=1e-12)
    # tau_ct, the feedback and the estimate are logged per task axis.
    assert series["tau_ct"].shape[1] == series["feedback"].shape[1] == series["tau_dis_hat"].shape[1] == 3


def test_a_closed_loop_run_is_reproducible_and_its_seed_matters():
    scenario = apply_overrides(load_scenario("bluerov2_heavy_alpha"), ["duration=1"])
    _, a, _ = closed_loop_run(scenario, "nl-pid")
    _, b, _ = closed_loop_run(scenario, "nl-pid")
    for name in ("q", "v", "q_measured", "tau_ct", "thrust"):
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    _, c, _ = closed_loop_run(apply_overrides(scenario, ["seed=1"]), "nl-pid")
    assert not np.array_equal(a["q_measured"], c["q_measured"])


def test_cli_runs_a_law_on_the_3d_vehicle(tmp_path):
    out = tmp_path / "run"
    r = auvms("run", "--scenario", "bluerov2_heavy_alpha", "--controller", "proposed", "--duration", "0.5",
              "--no-recording", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "max error x" in r.stdout
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["controller"] == "proposed" and set(metrics["tracking"]) == {"x", "y", "z"}
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"tool_desired_z_m", "task_force_z_N", "feedback_x_m_per_s", "disturbance_estimate_y_N"} <= set(header)
    assert (out / "fig_axis_error.png").is_file() and (out / "controller.dot").is_file()


def test_cli_table2_on_the_3d_vehicle_ranks_three_axes(tmp_path):
    out = tmp_path / "t2"
    r = auvms("table2", "--scenario", "bluerov2_heavy_alpha", "--duration", "0.5", "--out", str(out))
    assert r.returncode == 0, r.stderr
    table = json.loads((out / "table2.json").read_text())
    assert set(table["ours"]) == set(LAWS)
    assert {"z_max_error", "z_rms", "z_l2"} <= set(table["ranking"]["ours"])
    assert "| z ME | z RMS | z L2 |" in (out / "table2.md").read_text()


def test_cli_montecarlo_and_sweep_run_on_the_3d_vehicle(tmp_path):
    mc = tmp_path / "mc"
    r = auvms("montecarlo", "--scenario", "bluerov2_heavy_alpha", "--runs", "2", "--controllers", "proposed",
              "--duration", "0.3", "--workers", "1", "--quiet", "--out", str(mc))
    assert r.returncode == 0, r.stderr + r.stdout
    records = [json.loads(line) for line in (mc / "results.jsonl").read_text().splitlines()]
    assert [rec["status"] for rec in records] == ["ok", "ok"]
    assert "z_max_error" not in records[0]["metrics"] and set(records[0]["metrics"]["tracking"]) == {"x", "y", "z"}
    # The draws differ: each run's model factors and current were drawn for it.
    assert records[0]["labels"]["current_speed"] != records[1]["labels"]["current_speed"]
    assert "z ME" in (mc / "montecarlo.md").read_text()
    sw = tmp_path / "sw"
    r = auvms("sweep", "--scenario", "bluerov2_heavy_alpha", "--param", "controller.Kc=2,5", "--duration", "0.3",
              "--workers", "1", "--quiet", "--out", str(sw))
    assert r.returncode == 0, r.stderr + r.stdout
    assert len((sw / "results.jsonl").read_text().splitlines()) == 2


@pytest.mark.parametrize("setting, message", [
    ("controller.Kc=[1,2]", "'controller.Kc' = [1.0, 2.0]: expected 1 or 3 values (one per task axis: x, y, z)"),
    ("controller.uncertainty=0", "'controller.uncertainty' = 0.0: must be > 0"),
    ("controller.posture.joint_kp=[1,2]", "'controller.posture.joint_kp' = [1.0, 2.0]: expected 1 or 4 values"),
])
def test_bad_controller_settings_are_one_line_errors(tmp_path, setting, message):
    r = auvms("run", "--scenario", "bluerov2_heavy_alpha", "--controller", "proposed", "--set", setting,
              "--duration", "0.1", "--no-recording", "--out", str(tmp_path / "x"))
    assert r.returncode == 2
    assert message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "x").exists()


def test_montecarlo_ties_the_nominal_buoyancy_to_the_mass_unless_told_not_to():
    from auvms_drake.studies.montecarlo import draw

    scenario = load_scenario("bluerov2_heavy_alpha")
    tied = [draw(scenario, i)["uncertainty_factors"] for i in range(5)]
    untied_scenario = apply_overrides(scenario, ["montecarlo.tie_restoring_to_mass=false"])
    untied = [draw(untied_scenario, i)["uncertainty_factors"] for i in range(5)]
    for a, b in zip(tied, untied):
        assert a["restoring"] == a["mass"] == b["mass"]
        assert b["restoring"] != b["mass"]
        # Every other factor is the same draw either way (the stream does not move).
        assert {k: v for k, v in a.items() if k != "restoring"} == {k: v for k, v in b.items() if k != "restoring"}


def test_the_reconstructed_disturbance_is_a_known_force_at_the_tool():
    # Exact model, still water, no sensor or thruster lag: the only thing the nominal task
    # dynamics do not explain is a constant world force F pushed at the tool point, so the
    # true lumped task-space disturbance is F itself (J-bar' J' F = F), whatever the motion.
    from auvms_drake.report.disturbance_reconstruction import reconstruct
    from auvms_drake.scenario.tree import Wrench
    from auvms_drake.simulation.plant_model import scenario_plant

    scenario = apply_overrides(load_scenario("bluerov2_ideal"), ["duration=6"])
    for unit in scenario.thrusters.units:
        unit.time_constant = 0.0
    plant = scenario_plant(scenario).plant
    tool = plant.GetFrameByName(scenario.model.tool_frame)
    F = [0.6, -0.4, 0.5]
    scenario.disturbances = [Wrench(body=tool.body().name(), p_BoQ_B=tool.GetFixedPoseInBodyFrame().translation().tolist(),
                                    frame="world", wrench=[*F, 0.0, 0.0, 0.0])]
    sim, series = run(scenario, controller="nl-pid", budget_s=120.0)
    tau_dis = reconstruct(series["t"], series["q"], series["v"], series["tau_ct"], sim.control.model)
    late = series["t"] >= 1.0
    np.testing.assert_allclose(tau_dis[late].mean(axis=0), F, atol=1e-3)  # measured: 8e-5
    assert np.abs(tau_dis[late] - F).max() < 0.01  # per 10 ms interval too (measured: 1.8e-3 N)
