"""Benchmark: the general task model (PlantTaskModel) per control sample, against the planar hand path.

One "sample" is what the controller diagram asks of the block every 10 ms: new measured
q, v (so the cache is recomputed), the six outputs read, and the posture-integral update.
Measured for
- planar_hand: planar/task_model.NominalTaskModel (closed-form scalar math, the paper's plant);
- planar_general: PlantTaskModel on the planar URDF (planar_hydro_bodies, factor 0.8,
  joint friction), which gives the same outputs (tests/test_general_task_model.py);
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
from auvms_drake.control.general_task import GeneralTaskModel
from auvms_drake.control.nominal_plant import JointFrictionModel, NominalPlant, add_planar_auvms
from auvms_drake.control.plant_task_model import PlantTaskModel
from auvms_drake.control.posture import Posture
from auvms_drake.control.task_kinematics import EndEffectorTask
from auvms_drake.planar.task_space import NominalModel, task_terms
from auvms_drake.planar.general_water import planar_hydro_bodies
from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.planar.task_model import NominalTaskModel
from auvms_drake.scenario_io import load_scenario
from auvms_drake.vehicle.simulation import add_model, scenario_plant

OUTPUTS = ("mu", "mu_dot", "task_inertia", "task_bias", "jacobian", "null_space_force")


def planar_blocks():
    s = load_scenario("paper")
    c, ns, params = s.controller, s.controller.null_space, RigidBodyParams()
    q_nom = [0.0, 0.0, s.initial.psi, s.initial.th1, s.initial.th2]
    hand_model = NominalModel.from_plant(params, s.drag, s.added_mass, s.joint_friction, c.uncertainty, c.uncertainty_factors)
    hand = NominalTaskModel(hand_model, q_nom[2:], ns.kp, ns.kd, ns.ki, ns.integral_limit, s.control_period)
    nominal = NominalPlant(add_planar_auvms, planar_hydro_bodies(s.drag, s.added_mass, params), factor=c.uncertainty,
                           joint_friction=JointFrictionModel.from_config(["th1", "th2"], s.joint_friction))
    posture = Posture(nominal.plant, q_nom, ns.kp, ns.kd, ns.ki, ns.integral_limit)
    model = GeneralTaskModel(nominal, EndEffectorTask(nominal.plant, "end_effector", axes="xy"), posture)
    pure_hand = lambda q, v, I: task_terms(hand_model, q.tolist(), v.tolist(), q_nom[2:], ns.kp, ns.kd, I.tolist(), ns.ki)  # noqa: E731
    return hand, PlantTaskModel(model, s.control_period), np.array(q_nom), pure_hand, model


def rov_block(pose):
    s = load_scenario("bluerov2_heavy_alpha")
    _, _, q0, bodies = scenario_plant(s)
    nominal = NominalPlant(lambda p: add_model(p, s.model), bodies, factor=0.8, rho=s.water.density)
    posture = Posture(nominal.plant, q0, [4.0] * 7, [4.0] * 7, [2.0] * 7)
    model = GeneralTaskModel(nominal, EndEffectorTask(nominal.plant, s.model.tool_frame, pose=pose), posture)
    return PlantTaskModel(model, 0.01), q0, model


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
