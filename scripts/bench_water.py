"""Benchmark: the water systems (auvms_drake.water) on a BlueROV2-sized vehicle with a 4-link arm.

Five hydrodynamic bodies (the vehicle with the published BlueROV2 Heavy coefficients of
docs/vehicles/bluerov2_heavy_reach_alpha.md, sections 2-4, and four strip-theory cylinder
links, r = 0.02 m, 0.15 m long), a 0.2 m/s current, nq 11, nv 10. Prints and saves JSON
(default scripts/results/bench_water.json):

- per-call cost of each system's output calculation (timeit, best of --repeat, inputs
  cached; separate Buoyancy, Drag, AddedMass and the fused WaterFused);
- the same with the process's CPU time as the clock (robust when other jobs share the
  machine: "cpu" entries);
- the cost of one whole derivative evaluation of the diagram (state changed every call so
  nothing is cached), separate and fused, also with 8 thruster-like spatial forces given to
  add_water, and of the plant alone;
- a --duration s open-loop run (Drake's RK3 with error control, accuracy 1e-4, step capped at
  10 ms; constant body wrench and joint torques): wall time, real-time factor, derivative
  evaluations, and per system call counts.
Each measurement also times a fixed pure-Python loop (reference_loop_s) so a slow phase of
the shared machine can be told from a slow build.

    python scripts/bench_water.py [--repeat 5] [--duration 60] [--out FILE]
"""

import argparse
import pathlib
import time
import timeit

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import BasicVector, DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from profiling import CallCounter
from bench_io import machine_info, reference_workload_s, save_and_print
from auvms_drake.water import HydroBody, add_water, shapes

LINK = dict(mass=0.3, length=0.15, radius=0.02)


def rov_arm_urdf(links=4):
    """BlueROV2 Heavy rigid body (13.5 kg, inertia diag(0.26, 0.23, 0.37)) + a revolute chain."""
    m, L, r = LINK["mass"], LINK["length"], LINK["radius"]
    ixx, it = 0.5 * m * r * r, m * (3 * r * r + L * L) / 12
    parts = ['<robot name="rov"><link name="base"><inertial><mass value="13.5"/>'
             '<inertia ixx="0.26" iyy="0.23" izz="0.37" ixy="0" ixz="0" iyz="0"/></inertial></link>']
    parent = "base"
    for k in range(links):
        origin = "0.19 0 -0.12" if k == 0 else f"{L} 0 0"
        axis = "0 0 1" if k % 2 == 0 else "0 1 0"
        parts.append(
            f'<link name="link{k + 1}"><inertial><origin xyz="{L / 2} 0 0"/><mass value="{m}"/>'
            f'<inertia ixx="{ixx}" iyy="{it}" izz="{it}" ixy="0" ixz="0" iyz="0"/></inertial></link>'
            f'<joint name="j{k + 1}" type="continuous"><parent link="{parent}"/><child link="link{k + 1}"/>'
            f'<origin xyz="{origin}"/><axis xyz="{axis}"/></joint>'
        )
        parent = f"link{k + 1}"
    parts.append("</robot>")
    return "".join(parts)


def bodies(links=4):
    rov = HydroBody(
        "base", volume=0.0134, p_BoBc_B=[0.0, 0.0, 0.01],
        added_mass=[6.36, 7.12, 18.68, 0.189, 0.135, 0.222],
        linear_damping=[13.7, 0.0, 33.0, 0.0, 0.8, 0.0],
        quadratic_damping=[141.0, 217.0, 190.0, 1.19, 0.47, 1.5],
    )
    arm = [shapes.cylinder(f"link{k + 1}", LINK["radius"], LINK["length"], drag_coefficient=1.1,
                           p_BoC_B=[LINK["length"] / 2, 0, 0]) for k in range(links)]
    return [rov] + arm


def thruster_like_forces(plant, n=8):
    """n spatial forces on the vehicle (stand-ins for a Propeller's thrusters)."""
    forces = []
    for k in range(n):
        F = ExternallyAppliedSpatialForce()
        F.body_index = plant.GetBodyByName("base").index()
        F.p_BoBq_B = np.array([0.15 * (-1) ** k, 0.1 * (-1) ** (k // 2), 0.05 * (-1) ** (k // 4)])
        F.F_Bq_W = SpatialForce(np.zeros(3), np.array([2.0, -1.0, 0.5 * k]))
        forces.append(F)
    return forces


def build(fused, spatial=0):
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(rov_arm_urdf(), "urdf")
    plant.Finalize()
    wrench = np.zeros(plant.num_velocities())
    wrench[3:6] = [5.0, 2.0, 1.0]  # N, world frame (a stand-in for thrusters)
    wrench[2] = 0.3
    wrench[6:] = [0.2, -0.1, 0.05, 0.02]  # joint torques, N m
    forces = builder.AddSystem(ConstantVectorSource(wrench)).get_output_port()
    extra = {}
    if spatial:
        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(thruster_like_forces(plant, spatial))))
        extra["applied_spatial_force"] = source.get_output_port()
    water = add_water(builder, plant, bodies(), current_W=[0.2, 0.1, 0.0],
                      applied_generalized_force=forces, fused=fused, **extra)
    return builder.Build(), plant, water


def initial_state(plant):
    x = np.zeros(plant.num_positions() + plant.num_velocities())
    x[0] = 1.0
    x[7:11] = [0.3, 0.8, -0.6, 0.4]
    return x


def per_call_us(repeat, number=2000, timer=time.perf_counter):
    """Cost of each water system's output calculation with its inputs cached."""
    out = {}
    for fused in (False, True):
        diagram, plant, water = build(fused)
        context = diagram.CreateDefaultContext()
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), initial_state(plant))
        for system in water.python_systems:
            sub = system.GetMyContextFromRoot(context)
            for i in range(system.num_input_ports()):  # evaluate (and cache) every connected input
                port = system.get_input_port(i)
                if port.HasValue(sub):
                    port.Eval(sub)
            vector = BasicVector(plant.num_velocities())
            calc = system._calc
            best = min(timeit.repeat(lambda: calc(sub, vector), number=number, repeat=repeat, timer=timer))
            out[type(system).__name__] = 1e6 * best / number
    return out


def derivative_us(fused, repeat, number=1000, timer=time.perf_counter, spatial=0):
    """One derivative evaluation of the whole diagram, nothing cached (state changes)."""
    diagram, plant, _ = build(fused, spatial)
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    x = initial_state(plant)
    derivatives = diagram.AllocateTimeDerivatives()
    k = [0]

    def once():
        k[0] += 1
        x[-1] = 1e-9 * k[0]
        plant.SetPositionsAndVelocities(plant_context, x)
        diagram.CalcTimeDerivatives(context, derivatives)

    return 1e6 * min(timeit.repeat(once, number=number, repeat=repeat, timer=timer)) / number


def plant_alone_us(repeat, number=2000):
    """The same plant with no water: the floor under every figure above."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(rov_arm_urdf(), "urdf")
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    derivatives = diagram.AllocateTimeDerivatives()
    x = initial_state(plant)

    def once():
        x[-1] += 1e-9
        plant.SetPositionsAndVelocities(plant_context, x)
        diagram.CalcTimeDerivatives(context, derivatives)

    return 1e6 * min(timeit.repeat(once, number=number, repeat=repeat, timer=time.process_time)) / number


def open_loop(fused, duration, count_calls=False):
    """Times the open-loop run; with count_calls, runs it untimed under a CallCounter instead
    and returns the callbacks per Python water system."""
    diagram, plant, water = build(fused)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-4, max_step_size=0.01), simulator)
    context = simulator.get_mutable_context()
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), initial_state(plant))
    simulator.Initialize()
    if count_calls:
        with CallCounter(water.python_systems) as counter:
            simulator.AdvanceTo(duration)
        return counter.counts
    reference = reference_workload_s()
    start, cpu = time.perf_counter(), time.process_time()
    simulator.AdvanceTo(duration)
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu
    integrator = simulator.get_integrator()
    x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(context))
    return {
        "wall_time_s": wall,
        "realtime_factor": duration / wall,
        "cpu_time_s": cpu,
        "realtime_factor_cpu": duration / cpu,
        "reference_loop_s": reference,
        "steps": integrator.get_num_steps_taken(),
        "derivative_evaluations": integrator.get_num_derivative_evaluations(),
        "us_per_derivative_evaluation": 1e6 * wall / integrator.get_num_derivative_evaluations(),
        "final_state_finite": bool(np.isfinite(x).all()),
        "final_position_W": x[4:7].tolist(),
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench_water.json"))
    args = parser.parse_args()
    reference = reference_workload_s()
    calls = {"wall": per_call_us(args.repeat), "cpu": per_call_us(args.repeat, timer=time.process_time)}
    deriv = {
        "wall": {"separate": derivative_us(False, args.repeat), "fused": derivative_us(True, args.repeat)},
        "cpu": {"separate": derivative_us(False, args.repeat, timer=time.process_time),
                "fused": derivative_us(True, args.repeat, timer=time.process_time)},
        "cpu_with_8_spatial_forces": {
            "separate": derivative_us(False, args.repeat, timer=time.process_time, spatial=8),
            "fused": derivative_us(True, args.repeat, timer=time.process_time, spatial=8)},
        "cpu_plant_alone": plant_alone_us(args.repeat),
    }
    runs = {name: min((open_loop(fused, args.duration) for _ in range(max(1, args.repeat // 2))),
                      key=lambda r: r["wall_time_s"])
            for name, fused in (("separate", False), ("fused", True))}
    for name, fused in (("separate", False), ("fused", True)):
        runs[name]["python_system_calls"] = open_loop(fused, args.duration, count_calls=True)
    result = {
        "benchmark": "water systems, BlueROV2-sized vehicle + 4-link arm (5 hydrodynamic bodies), 0.2 m/s current",
        "per_call_us": calls,
        "per_derivative_evaluation_us": deriv,
        "open_loop": runs,
        "simulated_s": args.duration,
        "target_realtime_factor": 20.0,
        "reference_loop_s": reference,
        "machine": machine_info(),
    }
    save_and_print(result, args.out)


if __name__ == "__main__":
    main()
