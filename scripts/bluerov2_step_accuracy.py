"""Accuracy of the BlueROV2 Heavy + arm scenario's integration step against tight references.

Runs the shipped scenario `bluerov2_heavy_alpha` (every effect on: water, thrusters with
their lag, Gauss-Markov current, disturbance, joint torques, sensor lag) with the sensor
noise off (so the measured signals can be compared sample by sample; the noise does not
act on the plant, and without its RandomSource no sample event cuts the steps, which is
what a 50 Hz sensor gives a 20 ms step) and the log at 10 Hz, at several fixed-step RK3
steps, and compares each with the reference run (RK3, fixed 1 ms): the largest error
over the run and the error at 10 s, of

    p_WBo (m), the attitude (rad, angle of R_ref' R), the joint angles (rad), the body
    velocity nu_B (m/s linear, rad/s angular), the tool tip p_WT (m), the delivered thrusts
    (N), and the sensors' lagged outputs q_measured / v_measured (noise off).

The reference's own error is shown by a 2 ms run against it (RK3 is third order: the
1 ms run's error is about 1/8 of the 2 ms run's). The Gauss-Markov current is the same
draw in every run (seeded; updated every 0.1 s, a multiple of every step here).

    python scripts/bluerov2_step_accuracy.py [--duration 60] [--steps 0.002 0.005 0.01 0.02]
        [--implementation separate] [--out FILE]

Prints and saves JSON (default scripts/results/bluerov2_step_accuracy.json).
"""

import argparse
import pathlib
import sys
import time

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

from bench_io import machine_info, save_and_print
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation import build_simulation, timeseries

REFERENCE_STEP = 0.001


def run(step, duration, implementation):
    s = load_scenario("bluerov2_heavy_alpha")
    s.water.implementation = implementation
    s.sensors.noise_enabled = False
    s.log_period = 0.1
    s.simulator = SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=step, use_error_control=False)
    sim = build_simulation(s)
    sim.simulator.Initialize()
    start = time.perf_counter()
    sim.simulator.AdvanceTo(duration)
    wall = time.perf_counter() - start
    series = timeseries(sim)
    integrator = sim.simulator.get_integrator()
    return series, {"wall_time_s": round(wall, 3), "steps": integrator.get_num_steps_taken(),
                    "derivative_evaluations": integrator.get_num_derivative_evaluations()}


def _attitude_angle(q_ref, q):
    """Angle (rad) of the rotation between two unit quaternions [w, x, y, z], per row: of
    q_ref^-1 q, 2 atan2(|xyz|, |w|) (accurate for tiny angles, where arccos of the dot
    product rounds to 0)."""
    w0, v0 = q_ref[:, 0], q_ref[:, 1:]
    w1, v1 = q[:, 0], q[:, 1:]
    w = w0 * w1 + np.sum(v0 * v1, axis=1)
    v = w0[:, None] * v1 - w1[:, None] * v0 - np.cross(v0, v1)
    return 2.0 * np.arctan2(np.linalg.norm(v, axis=1), np.abs(w))


def errors(ref, cand, layout_q, layout_jq, t_check):
    """{quantity: {"max": largest error over the run, "at_t": error at t_check}}."""
    assert np.allclose(ref["t"], cand["t"]), "runs logged at different times"
    k = int(np.argmin(np.abs(ref["t"] - t_check)))
    vq = layout_q
    per_sample = {
        "p_WBo_m": np.linalg.norm(cand["p_WBo"] - ref["p_WBo"], axis=1),
        "attitude_rad": _attitude_angle(ref["q"][:, vq.start:vq.start + 4], cand["q"][:, vq.start:vq.start + 4]),
        "joint_angles_rad": np.abs(cand["q"][:, layout_jq] - ref["q"][:, layout_jq]).max(axis=1),
        "nu_B_linear_m_per_s": np.linalg.norm(cand["nu_B"][:, :3] - ref["nu_B"][:, :3], axis=1),
        "nu_B_angular_rad_per_s": np.linalg.norm(cand["nu_B"][:, 3:] - ref["nu_B"][:, 3:], axis=1),
        "tool_tip_m": np.linalg.norm(cand["p_WT"] - ref["p_WT"], axis=1),
        "thrust_N": np.abs(cand["thrust"] - ref["thrust"]).max(axis=1),
        "q_measured": np.abs(cand["q_measured"] - ref["q_measured"]).max(axis=1),
        "v_measured": np.abs(cand["v_measured"] - ref["v_measured"]).max(axis=1),
    }
    return {name: {"max": float(f"{e.max():.3g}"), "at_t": float(f"{e[k]:.3g}")} for name, e in per_sample.items()}


def main():
    parser = argparse.ArgumentParser(description="BlueROV2 Heavy + arm: error of the RK3 step against a 1 ms reference")
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--steps", type=float, nargs="+", default=[0.002, 0.005, 0.01, 0.02])
    parser.add_argument("--implementation", default="separate", choices=["separate", "fused"])
    parser.add_argument("--check-time", type=float, default=10.0, help="the time of the at_t errors (default 10 s)")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bluerov2_step_accuracy.json"))
    args = parser.parse_args()
    if not args.duration > 0 or any(not h > 0 for h in args.steps):
        print("error: --duration and --steps must be > 0", file=sys.stderr)
        return 2
    ref, ref_cost = run(REFERENCE_STEP, args.duration, args.implementation)
    s = load_scenario("bluerov2_heavy_alpha")
    sim = build_simulation(s)
    layout = sim.layout
    reference_motion = {
        "vehicle_travel_m": float(np.linalg.norm(ref["p_WBo"][-1] - ref["p_WBo"][0])),
        "max_speed_m_per_s": float(np.linalg.norm(ref["nu_B"][:, :3], axis=1).max()),
        "max_joint_excursion_rad": float(np.abs(ref["q"][:, layout.joint_q] - ref["q"][0, layout.joint_q]).max()),
    }
    results = {}
    for h in args.steps:
        cand, cost = run(h, args.duration, args.implementation)
        results[f"{h * 1000:g} ms"] = {"step_s": h, **cost, "error": errors(ref, cand, layout.base.q, layout.joint_q, args.check_time)}
    save_and_print({
        "benchmark": "bluerov2_heavy_alpha: fixed-step RK3 against RK3 at 1 ms (sensor noise off, log 10 Hz)",
        "duration_s": args.duration,
        "water_implementation": args.implementation,
        "check_time_s": args.check_time,
        "reference": {"step_s": REFERENCE_STEP, **ref_cost, "motion": reference_motion},
        "steps": results,
        "machine": machine_info(),
        "command": "python scripts/bluerov2_step_accuracy.py " + " ".join(sys.argv[1:]),
    }, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
