"""Open-loop BlueROV2 Heavy + 4-DOF arm in water: a constant body wrench for 10 s.

Runs the shipped scenario bluerov2_heavy_alpha open loop (auvms_drake/simulation: the same
builder as every run): the plant from models/bluerov2_heavy_alpha.urdf; water (buoyancy, drag, exact added mass of the vehicle and
the five arm links, auvms_drake.water.add_water) with the trim float of
docs/vehicles/bluerov2_heavy_reach_alpha.md section 8.5; 8 thrusters (allocation of the body
wrench, T200 limits, 0.1 s lag, Drake Propeller); a seeded 3-D Gauss-Markov current; a
constant world-frame disturbance wrench; constant joint torques that hold the arm at rest;
sensors (lag, seeded noise). Prints the final true and measured pose.

    python scripts/example_bluerov2_open_loop.py [--duration 10] [--wrench 20 0 0 0 0 0]
        [--seed 0] [--meshcat-html FILE]

Wrench in Fossen order [X, Y, Z, K, M, N] (N, N m) about the vehicle's CG, in its FLU body
frame (x forward, y port, z up).
"""

import argparse
import math
import os
import sys
import tempfile

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.common.eigen_geometry import Quaternion


def _finite(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return x


def _positive(text):
    x = _finite(text)
    if x <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return x


def describe(q, names):
    quat = Quaternion(np.asarray(q[:4]) / np.linalg.norm(q[:4]))
    rpy = RollPitchYaw(quat).vector()
    lines = [
        f"  p_WBo (m)              = [{q[4]:+.4f}, {q[5]:+.4f}, {q[6]:+.4f}]",
        f"  roll, pitch, yaw (deg) = [{math.degrees(rpy[0]):+.3f}, {math.degrees(rpy[1]):+.3f}, {math.degrees(rpy[2]):+.3f}]",
    ]
    lines += [f"  {n:24s} = {v:+.4f} rad" for n, v in zip(names[7:], q[7:])]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=_positive, default=10.0, help="simulated seconds (default 10)")
    parser.add_argument("--wrench", type=_finite, nargs=6, default=[20.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                        metavar="W", help="body wrench X Y Z K M N (default 20 0 0 0 0 0)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random source (default 0)")
    parser.add_argument("--meshcat-html", default=None, help="also write a Meshcat recording to this new file")
    args = parser.parse_args(argv)
    if args.meshcat_html and os.path.exists(args.meshcat_html):
        print(f"error: {args.meshcat_html} exists; not overwriting it", file=sys.stderr)
        return 2
    if args.meshcat_html and not os.path.isdir(os.path.dirname(os.path.abspath(args.meshcat_html))):
        print(f"error: the folder of {args.meshcat_html} does not exist", file=sys.stderr)
        return 2

    from auvms_drake.errors import SimulationDiverged
    from auvms_drake.scenario import apply_overrides, load_scenario
    from auvms_drake.simulation import advance, build_simulation, timeseries

    scenario = apply_overrides(load_scenario("bluerov2_heavy_alpha"),
                               [f"open_loop.wrench_B={list(args.wrench)}", f"seed={args.seed}", f"duration={args.duration!r}"])
    sim = build_simulation(scenario)  # open loop: the scenario's constant commands
    names = [n.replace("bluerov2_heavy_alpha_", "") for n in sim.plant.GetPositionNames()]
    trim = sim.station.trim
    print(f"nq = {sim.plant.num_positions()}, nv = {sim.plant.num_velocities()}; "
          f"trim float {trim[0] * 1e3:.3f} L at x = {trim[1][0]:.3f} m")
    try:
        advance(sim, args.duration)
    except SimulationDiverged as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    context = sim.simulator.get_context()
    q = sim.plant.GetPositions(sim.plant.GetMyContextFromRoot(context))
    q_meas = sim.station.outputs["q_measured"].Eval(sim.station.sensors.GetMyContextFromRoot(context))
    print(f"after {args.duration:g} s with wrench_B = {list(args.wrench)}:")
    print("true:")
    print(describe(q, names))
    print("measured (lag + noise):")
    print(describe(q_meas, names))
    if args.meshcat_html:
        from auvms_drake.report.recording import recording_html

        # A replay of the logged run (nothing visual is in the simulated diagram); whole or
        # not at all: a temporary file beside the target, then renamed.
        page = recording_html(scenario, "none", timeseries(sim))
        folder = os.path.dirname(os.path.abspath(args.meshcat_html))
        with tempfile.NamedTemporaryFile("w", dir=folder, delete=False, suffix=".tmp") as tmp:
            tmp.write(page)
        os.replace(tmp.name, args.meshcat_html)
        print(f"wrote {args.meshcat_html}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
