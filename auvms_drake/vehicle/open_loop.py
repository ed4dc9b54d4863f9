"""The BlueROV2 Heavy + arm in water, open loop, from a few Python options.

    sim = build_bluerov2_open_loop(OpenLoopOptions(wrench_B=[20, 0, 0, 0, 0, 0]))
    sim.simulator.AdvanceTo(10.0)

A thin front to the one 3-D builder, vehicle/simulation.py: the options become the shipped
`bluerov2_heavy_alpha` VehicleScenario (vehicle/scenario.py's defaults) with these fields
changed, and `build_vehicle_simulation` wires it:

    ConstantVectorSource wrench_B (6) or thrust (8) -> Thrusters --+  (allocation, limits, lag, Propeller)
    disturbance (constant world wrench or BodyWrench) -------------+-> sum_spatial_forces -> add_water(applied_spatial_force)
    OceanCurrent3D velocity_W ----------------------------------------------------------> add_water(current_W)
    ConstantVectorSource joint torques (4) -> Saturation +-9 N m -----------------------> add_water(actuation)
    plant.state -> StateSensors (lag, seeded noise) -> q_measured, v_measured

add_water (auvms_drake.water) adds buoyancy, drag and exact added mass of every body and
connects the plant's applied forces. Joint torques: `joint_torques` given, or by default the
constant torques that hold the arm against its own weight and buoyancy at the initial
configuration with the vehicle level (vehicle.model.hold_torques; computed once; open loop,
not a controller; zero when the water is off, since then everything falls freely together).
The default initial arm configuration is the hanging rest (bluerov2_heavy.HANGING_ARM_POSITIONS),
where those torques are zero and the rest is stable; from the doc's stretched pose a
constant hold torque is an unstable balance and the arm turns over once the vehicle moves.
"""

from __future__ import annotations

import dataclasses as dc
import typing

import numpy as np
from pydrake.systems.analysis import Simulator, SimulatorConfig

from auvms_drake.vehicles import bluerov2_heavy as rov
from auvms_drake.physics.current import GaussMarkovCurrent3D
from auvms_drake.vehicle.model import hold_torques  # noqa: F401  (its home before vehicle/model.py)
from auvms_drake.vehicle.scenario import VehicleScenario
from auvms_drake.physics.sensors import StateSensorConfig, StateSensors
from auvms_drake.vehicle.simulation import build_vehicle_simulation


def _default_simulator():
    return VehicleScenario().simulator  # fixed-step RK3 at 10 ms, as the scenario


@dc.dataclass
class OpenLoopOptions:
    """What the open-loop run applies. Wrenches in Fossen order [f; m] (N, N m)."""

    wrench_B: typing.List[float] = dc.field(default_factory=lambda: [20.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    thrust_command: typing.List[float] = dc.field(default_factory=list)  # 8 values: per-thruster mode
    joint_torques: typing.List[float] = dc.field(default_factory=list)  # 4 values; empty: static hold
    arm_positions: typing.List[float] = dc.field(default_factory=lambda: list(rov.HANGING_ARM_POSITIONS))
    current: object = dc.field(default_factory=GaussMarkovCurrent3D)
    disturbance_frame: str = "world"  # "world" | "body" | "none"
    disturbance_wrench: typing.List[float] = dc.field(default_factory=lambda: [2.0, 1.0, 0.0, 0.0, 0.0, 0.05])
    sensors: StateSensorConfig = dc.field(default_factory=StateSensorConfig)
    water: bool = True
    fused_water: bool = False  # add_water(fused=True): the three water laws in one system (faster)
    trim: bool = True  # the massless float of docs/vehicles/bluerov2_heavy_reach_alpha.md [8.5]
    rho: float = rov.WATER_DENSITY
    seed: int = 0
    log_period: float = 0.1
    simulator: SimulatorConfig = dc.field(default_factory=_default_simulator)


@dc.dataclass
class OpenLoopSimulation:
    diagram: object
    simulator: Simulator
    plant: object
    scene_graph: object
    thrusters: object
    sensors: StateSensors
    water: object
    hydro_bodies: list
    log_state: object
    log_measured_q: object
    trim: tuple

    def plant_context(self):
        return self.plant.GetMyContextFromRoot(self.simulator.get_context())


def _check(values, n, key, allow_empty=False):
    a = np.asarray(values, dtype=float).reshape(-1)
    if allow_empty and a.size == 0:
        return a
    if a.shape != (n,) or not np.isfinite(a).all():
        raise ValueError(f"{key} must be {n} finite numbers, got {np.asarray(values).reshape(-1).tolist()}")
    return a


def open_loop_scenario(opts: OpenLoopOptions) -> VehicleScenario:
    """The shipped 3-D scenario with the options' fields set (checked as the options were)."""
    _check(opts.wrench_B, 6, "wrench_B")
    _check(opts.thrust_command, len(rov.THRUSTER_TABLE), "thrust_command", allow_empty=True)
    _check(opts.joint_torques, len(rov.ARM_JOINTS), "joint_torques", allow_empty=True)
    _check(opts.arm_positions, len(rov.ARM_JOINTS), "arm_positions")
    _check(opts.disturbance_wrench, 6, "disturbance_wrench")
    if opts.disturbance_frame not in ("world", "body", "none"):
        raise ValueError(f"disturbance_frame must be 'world', 'body' or 'none', got {opts.disturbance_frame!r}")
    s = VehicleScenario(seed=opts.seed, log_period=opts.log_period, current=opts.current, sensors=opts.sensors,
                        simulator=opts.simulator)
    s.water.enabled, s.water.density, s.water.trim_float = opts.water, opts.rho, opts.trim
    s.water.implementation = "fused" if opts.fused_water else "separate"
    s.disturbance.frame, s.disturbance.wrench = opts.disturbance_frame, [float(x) for x in opts.disturbance_wrench]
    command = s.open_loop
    command.wrench_B, command.joint_torques = [float(x) for x in opts.wrench_B], [float(x) for x in opts.joint_torques]
    if len(opts.thrust_command):
        command.thruster_command, command.thrust = "thrust", [float(x) for x in opts.thrust_command]
    s.initial.joint_positions = [float(x) for x in opts.arm_positions]
    return s


def build_bluerov2_open_loop(opts: OpenLoopOptions | None = None, meshcat=None) -> OpenLoopSimulation:
    """The diagram and an initialized-ready Simulator; see the module docstring."""
    sim = build_vehicle_simulation(open_loop_scenario(OpenLoopOptions() if opts is None else opts), meshcat=meshcat)
    return OpenLoopSimulation(sim.diagram, sim.simulator, sim.plant, sim.diagram.GetSubsystemByName("scene_graph"),
                              sim.thrusters, sim.sensors, sim.water, sim.hydro_bodies, sim.loggers["state"],
                              sim.loggers["q_measured"], sim.trim)
