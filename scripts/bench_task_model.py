"""Benchmark: the general task model (PlantTaskModel) per control sample, against the planar hand path.

One "sample" is what the controller diagram asks of the block every 10 ms: new measured
q, v (so the cache is recomputed), the six outputs read, and the posture-integral update.
Measured for
- planar_hand: planar/task_model.NominalTaskModel (closed-form scalar math, the paper's plant);
- planar_general: PlantTaskModel on the paper scenario (its water bodies, factor 0.8, joint
  friction), which gives the same outputs (tests/test_general_task_model.py);
- rov_point, rov_pose: PlantTaskModel on the BlueROV2 Heavy + arm (nq 11, nv 10, six water
  bodies, factor 0.8), 3-axis point task and 6-axis pose task;
and the pure function calls underneath (task_terms; GeneralTaskModel.terms). Best of
--repeat runs of --samples samples each (the shared machine drifts); each run also times a
fixed pure-Python loop (reference_loop_s). Prints and saves JSON (default
scripts/results/bench_task_model.json).

    python scripts/bench_task_model.py [--samples 2000] [--repeat 5] [--out FILE]
"""

import argparse
import pathlib
import time

import numpy as np

from bench_io import machine_info, reference_workload_s, save_and_print
from pydrake.systems.framework import DiagramBuilder

from auvms_drake.control.plant_task_model import PlantTaskModel
from auvms_drake.control.task_axes import task_axes
from auvms_drake.planar.task_space import task_terms
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation.controller import general_task_model, make_controller
from auvms_drake.simulation.station import add_auvms

OUTPUTS = ("mu", "mu_dot", "task_inertia", "task_bias", "jacobian", "null_space_force")


def _station(name, overrides=()):
    scenario = apply_overrides(load_scenario(name), list(overrides))
    return scenario, add_auvms(DiagramBuilder(), scenario)


def planar_blocks():
    """The planar hand block (the paper scenario's controller on the fast path) and the
    general block on the same scenario, with the pure functions under each."""
    s, station = _station("paper")
    control = make_controller(s, "proposed", station)
    hand = control.diagram.GetSubsystemByName("nominal_task_model")
    hand_model = control.model
    q_nom = np.asarray(station.q0)
    p = s.controller.posture
    kp, kd, ki = [p.attitude_kp[2], *p.joint_kp * 2], [p.attitude_kd[2], *p.joint_kd * 2], [p.attitude_ki[2], *p.joint_ki * 2]
    model = general_task_model(s, station, task_axes("position", "planar"))
    pure_hand = lambda q, v, I: task_terms(hand_model, q.tolist(), v.tolist(), q_nom[2:].tolist(), kp, kd, I.tolist(), ki)  # noqa: E731
    return hand, PlantTaskModel(model, s.controller.period), q_nom, pure_hand, model


def rov_block(pose):
    s, station = _station("bluerov2_pose" if pose else "bluerov2_heavy_alpha")
    model = general_task_model(s, station, task_axes(s.controller.task, "floating"))
    return PlantTaskModel(model, 0.01), np.asarray(station.q0), model


def states(q0, n, rng, quaternion):
    qs = q0 + 0.2 * rng.normal(size=(n, q0.size))
    if quaternion:
        qs[:, :4] /= np.linalg.norm(qs[:, :4], axis=1, keepdims=True)
    return qs, 0.2 * rng.normal(size=(n, q0.size - (1 if quaternion else 0)))


def time_block(system, qs, vs):
    """Wall seconds per sample: new inputs, six outputs, one posture update."""
    context = system.CreateDefaultContext()
    q_port, v_port = system.GetInputPort("q_measured"), system.GetInputPort("v_measured")
    ports = [system.GetOutputPort(n) for n in OUTPUTS]
    start = time.perf_counter()
    for q, v in zip(qs, vs):
        q_port.FixValue(context, q)
        v_port.FixValue(context, v)
        for p in ports:
            p.Eval(context)
        system.EvalUniquePeriodicDiscreteUpdate(context)
    return (time.perf_counter() - start) / len(qs)


def time_pure(f, qs, vs, k):
    integral = np.zeros(k)
    start = time.perf_counter()
    for q, v in zip(qs, vs):
        f(q, v, integral)
    return (time.perf_counter() - start) / len(qs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench_task_model.json"))
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    hand, general, q_nom, pure_hand, planar_model = planar_blocks()
    rov_point, q0, point_model = rov_block(False)
    rov_pose, _, pose_model = rov_block(True)
    pq, pv = states(q_nom, args.samples, rng, False)
    rq, rv = states(q0, args.samples, rng, True)
    cases = {
        "planar_hand_block": lambda: time_block(hand, pq, pv),
        "planar_general_block": lambda: time_block(general, pq, pv),
        "rov_point_block": lambda: time_block(rov_point, rq, rv),
        "rov_pose_block": lambda: time_block(rov_pose, rq, rv),
        "planar_hand_function": lambda: time_pure(pure_hand, pq, pv, 3),
        "planar_general_function": lambda: time_pure(planar_model.terms, pq, pv, 3),
        "rov_point_function": lambda: time_pure(point_model.terms, rq, rv, 7),
        "rov_pose_function": lambda: time_pure(pose_model.terms, rq, rv, 7),
    }
    best = {name: float("inf") for name in cases}
    reference = []
    for _ in range(args.repeat):
        reference.append(reference_workload_s())
        for name, run in cases.items():
            best[name] = min(best[name], run())
    us = {f"{name}_us_per_sample": round(1e6 * t, 1) for name, t in best.items()}
    result = {
        "what": "microseconds per control sample (best of repeats): block = new q, v inputs, the six outputs, the posture update; function = the terms computation alone",
        "samples": args.samples,
        "repeat": args.repeat,
        **us,
        "planar_general_over_hand_block": round(best["planar_general_block"] / best["planar_hand_block"], 2),
        "rov_point_share_of_a_10ms_sample": round(best["rov_point_block"] / 0.01, 4),
        "reference_loop_s": [round(r, 4) for r in reference],
        "machine": machine_info(),
    }
    save_and_print(result, args.out)


if __name__ == "__main__":
    main()
