"""Builds a scenario's diagram, simulates it with Drake's Simulator, returns the logs.

The same scenario and seed give the same run: every random source in the diagram is a
Drake RandomSource, and the root context is randomized from `RandomGenerator(seed)` alone.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput, ZeroOrderHold

from auvms_drake.planar import kinematics
from auvms_drake.control.controllers import holds_its_outputs, make_controller
from auvms_drake.diagram import add_auvms, add_loggers, add_open_loop_commands
from auvms_drake.studies.ranking import TASK_AXES
from auvms_drake.planar.plant import initial_configuration
from auvms_drake.scenario import Scenario

# A state beyond these is not a slow underwater vehicle any more: stop and say when.
DIVERGENCE_SPEED = 1e3


class SimulationDiverged(RuntimeError):
    """The state became non-finite or absurdly fast; the message names the time."""


@dataclasses.dataclass
class BuiltSimulation:
    diagram: object
    simulator: Simulator
    handles: object
    loggers: object
    control: object | None = None


def build_simulation(scenario: Scenario, controller: str = "none", watch=None) -> BuiltSimulation:
    """The full diagram for a scenario, wrapped in an initialized-ready Simulator.

    watch: a live view (visualization.LiveView), or any callable that, given the plant
    handles, returns a function of the root context. The Simulator's monitor calls that
    function after every step. Nothing is added to the diagram for it: a visualizer
    inside would add publish events, and the Simulator ends a step at each one, which
    changes the fixed-step numbers (docs/visualization.md).
    """
    builder = DiagramBuilder()
    handles = add_auvms(builder, scenario, command_holds=not holds_its_outputs(scenario, controller))
    control = None
    if controller == "none":
        add_open_loop_commands(builder, handles, scenario)
    else:
        control = add_controller(builder, handles, scenario, controller)
    loggers = add_loggers(builder, handles, scenario.log_period)
    if control is not None:
        loggers.diagnostics = LogVectorOutput(control.diagnostics_port, builder, scenario.log_period)
        loggers.diagnostics.set_name("log_controller_diagnostics")
    diagram = builder.Build()
    diagram.set_name("auvms_simulation")
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    _set_initial_conditions(diagram, simulator.get_mutable_context(), handles, scenario)
    _latch_holds(diagram, simulator.get_mutable_context())
    _install_divergence_monitor(simulator, handles.plant, watch(handles) if watch is not None else None)
    return BuiltSimulation(diagram, simulator, handles, loggers, control)


def add_controller(builder, handles, scenario: Scenario, law: str):
    """Wires the controller sub-diagram between the sensors and the actuators.

    The plant side holds the commands (C++ ZeroOrderHolds, diagram.py) and another hold
    keeps the diagnostics, so nothing evaluates the Python controller between samples;
    a controller whose outputs are discrete state (fused) needs neither.
    """
    control = make_controller(scenario, law, handles.params)
    ctrl = builder.AddSystem(control.diagram)
    sensors = handles.sensors
    builder.Connect(sensors.GetOutputPort("q_measured"), ctrl.GetInputPort("q_measured"))
    builder.Connect(sensors.GetOutputPort("v_measured"), ctrl.GetInputPort("v_measured"))
    builder.Connect(ctrl.GetOutputPort("body_wrench_B"), handles.body_wrench_input)
    builder.Connect(ctrl.GetOutputPort("joint_torques"), handles.joint_torque_input)
    control.diagnostics_port = ctrl.GetOutputPort("diagnostics")
    if not holds_its_outputs(scenario, law):
        diag_hold = builder.AddSystem(ZeroOrderHold(scenario.control_period, 6))
        diag_hold.set_name("diagnostics_hold")
        builder.Connect(ctrl.GetOutputPort("diagnostics"), diag_hold.get_input_port())
        control.diagnostics_port = diag_hold.get_output_port()
    handles.python_systems.extend(control.python_systems)
    return control


def _set_initial_conditions(diagram, context, handles, scenario: Scenario):
    diagram.SetRandomContext(context, RandomGenerator(scenario.seed))
    plant = handles.plant
    q0 = initial_configuration(scenario.initial, handles.params)
    v0 = np.asarray(scenario.initial.v, dtype=float)
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), np.concatenate([q0, v0]))
    # A sensor starts settled on the true state, not at zero.
    if scenario.sensors.dynamics_enabled:
        lag = handles.sensors.GetSubsystemByName("sensor_dynamics")
        lag.set_initial_output_value(lag.GetMyMutableContextFromRoot(context), np.concatenate([q0, v0]))


def _latch_holds(diagram, context):
    """Starts every ZeroOrderHold at its input's value at t = 0 (not at zero), so the
    first logged sample already shows the first command."""
    holds = []

    def collect(system):
        for sub in system.GetSystems() if hasattr(system, "GetSystems") else ():
            if isinstance(sub, ZeroOrderHold):
                holds.append(sub)
            collect(sub)

    collect(diagram)
    # No hold here feeds another hold's input, so the order does not matter.
    for hold in holds:
        hold_context = hold.GetMyMutableContextFromRoot(context)
        hold.SetVectorState(hold_context, hold.get_input_port().Eval(hold_context))


def _install_divergence_monitor(simulator, plant, on_step=None):
    """Stops a diverging run; also calls on_step(root_context) (a live view) after each
    step that did not diverge."""
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    limit = DIVERGENCE_SPEED**2
    ok = EventStatus.Succeeded()  # reused: the monitor runs at every step

    def check(root_context):
        v = plant.GetVelocities(plant_context)
        # One dot product per step: NaN fails the comparison too.
        if v.dot(v) < limit:
            return ok
        return EventStatus.Failed(plant, f"state not finite or faster than {DIVERGENCE_SPEED:g}")

    def check_then_show(root_context):
        status = check(root_context)
        if status is ok:
            on_step(root_context)
        return status

    simulator.set_monitor(check if on_step is None else check_then_show)


def advance(sim: BuiltSimulation, duration: float) -> float:
    """Runs to `duration`; returns the wall time. Raises SimulationDiverged with the time."""
    simulator = sim.simulator
    simulator.Initialize()
    start = time.perf_counter()
    try:
        simulator.AdvanceTo(duration)
    except RuntimeError as e:
        t = simulator.get_context().get_time()
        reason = " ".join(str(e).split())
        if 'failed with message: "' in reason:  # Drake's wrapper around the monitor's own words
            reason = reason.split('failed with message: "', 1)[1].rstrip('"')
        raise SimulationDiverged(f"simulation diverged at t = {t:.3f} s ({reason[:200]})") from None
    return time.perf_counter() - start


def timeseries(sim: BuiltSimulation) -> dict[str, np.ndarray]:
    """The logged signals as arrays with one row per sample (names as in timeseries.npz;
    outputs.COLUMNS gives each column's name and unit).

    The controller's held signals (tau_ct, feedback, tau_dis_hat) in row k + 1 are those
    computed at t_k and in effect over [t_k, t_k+1]: a logger samples a held value just
    before the hold updates. Row 0 repeats row 1 (the holds are latched at t = 0).
    """
    context = sim.simulator.get_context()

    def data(sink):
        return sink.FindLog(context).data().T

    state_log = sim.loggers.state.FindLog(context)
    t = state_log.sample_times()
    state = state_log.data().T
    q = state[:, :5]
    series = {
        "t": t,
        "q": q,
        "v": state[:, 5:],
        "q_measured": data(sim.loggers.q_measured),
        "v_measured": data(sim.loggers.v_measured),
        "ee": kinematics.forward_kinematics(q, sim.handles.params),
        "thrust": data(sim.loggers.thrust),
        "current": data(sim.loggers.current),
        "saturation_scale": data(sim.loggers.saturation_scale)[:, 0],
        "joint_torque": data(sim.loggers.joint_torque),
    }
    if sim.control is not None:
        diag = data(sim.loggers.diagnostics)
        series["tau_ct"], series["feedback"], series["tau_dis_hat"] = diag[:, :2], diag[:, 2:4], diag[:, 4:]
        series["ee_desired"] = sim.control.trajectory.sample(t)[0]
    n = min(len(v) for v in series.values())  # sinks of one period share sample times
    return {k: v[:n] for k, v in series.items()}


def tracking_metrics(series, after: float = 0.0) -> dict:
    """Per axis: max |e|, RMS of e over the samples, and L2 = sqrt(integral e^2 dt).

    e = mu_d - mu sampled every log period from t >= after (docs/control.md: this reading
    of the paper's ME, RMS, L2 makes L2 / RMS = sqrt(duration), ~13.4 for 180 s, close to
    the paper's ratio of ~14).
    """
    keep = series["t"] >= after
    t = series["t"][keep]
    err = series["ee_desired"][keep] - series["ee"][keep]
    out = {}
    for k, axis in enumerate(TASK_AXES[: err.shape[1]]):
        e = err[:, k]
        out[axis] = {
            "max_error": float(np.max(np.abs(e))),
            "rms": float(np.sqrt(np.mean(e * e))),
            "l2": float(np.sqrt(np.trapezoid(e * e, t))),
        }
    return out


def open_loop_metrics(series, wall_time: float, duration: float) -> dict:
    """Summary of an uncontrolled run (what a reader checks first)."""
    speed = np.hypot(series["v"][:, 0], series["v"][:, 1])
    return {
        "duration_s": duration,
        "wall_time_s": wall_time,
        "realtime_factor": duration / wall_time if wall_time > 0 else math.inf,
        "samples": int(len(series["t"])),
        "final_q": series["q"][-1].tolist(),
        "final_v": series["v"][-1].tolist(),
        "end_effector_start": series["ee"][0].tolist(),
        "end_effector_end": series["ee"][-1].tolist(),
        "max_vehicle_speed": float(speed.max()),
        "max_abs_thrust": float(np.abs(series["thrust"]).max()),
        "max_abs_joint_torque": np.abs(series["joint_torque"]).max(axis=0).tolist(),
        "saturated_fraction": float(np.mean(series["saturation_scale"] < 1.0)),
    }


# The unit of every entry metrics.json can hold (written beside them as "units").
_TRACKING_UNITS = "per axis x, y of e = mu_d - mu: max_error m, rms m, l2 m s^0.5 (sqrt of integral e^2 dt)"
METRIC_UNITS = {
    "duration_s": "s",
    "wall_time_s": "s",
    "realtime_factor": "simulated s per wall-clock s",
    "samples": "count",
    "final_q": "[m, m, rad, rad, rad] ([x, y, psi, th1, th2])",
    "final_v": "[m/s, m/s, rad/s, rad/s, rad/s]",
    "end_effector_start": "[m, m] in W",
    "end_effector_end": "[m, m] in W",
    "max_vehicle_speed": "m/s",
    "max_abs_thrust": "N (largest of the four thrusters)",
    "max_abs_joint_torque": "[N m, N m] (th1, th2, applied)",
    "saturated_fraction": "fraction of samples with the thrust limit active (0..1)",
    "controller": "name of the control law",
    "tracking": _TRACKING_UNITS + ", whole run",
    "tracking_after_5s": _TRACKING_UNITS + ", from t = 5 s on",
}


def metric_units(metrics: dict) -> dict:
    """The units of the entries of `metrics`, from METRIC_UNITS ('unstated' for an entry
    added without one; a test holds every entry of a run to having one)."""
    return {k: METRIC_UNITS.get(k, "unstated") for k in metrics if k != "units"}
