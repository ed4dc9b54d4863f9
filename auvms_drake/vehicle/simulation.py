"""A 3-D vehicle scenario (vehicle/scenario.py) as a Drake diagram, simulated, and its logs.

    sim = build_vehicle_simulation(scenario)
    wall = advance(sim, scenario.duration)          # auvms_drake.simulate.advance
    series = vehicle_timeseries(sim)                 # arrays sized by the plant, with names

The diagram (one block per scenario branch; nothing visual in it, docs/visualization.md):

    open_loop: ConstantVectorSource wrench_B (6) or thrust (n) -> Thrusters ----+
    disturbance: constant world wrench (C++) or BodyWrench (Propeller) ---------+-> sum_spatial_forces
    current: OceanCurrent3D velocity_W ------------------------------------------|-> add_water(current_W)
    open_loop: ConstantVectorSource joint torques -> Saturation (effort limits) -|-> add_water(actuation)
                                                                                 +-> add_water(applied_spatial_force)
    plant.state -> StateSensors -> q_measured, v_measured
    loggers: state, q_measured, v_measured, thrust, thrust_command, saturation_scale, current, joint_torque

add_water connects the plant's applied forces and the water's Buoyancy, Drag and AddedMass
(or WaterFused). Every random source is a Drake RandomSource seeded from
`RandomGenerator(scenario.seed)` through the root context, so a scenario and seed give one
run, bit for bit. Sizes all come from the plant and the scenario's lists, never from the
planar model.
"""

import dataclasses as dc
import math
import pathlib

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, Saturation, ZeroOrderHold

from auvms_drake.control.posture import rotation_vector
from auvms_drake.scenario_io import ScenarioError
from auvms_drake.report.outputs import FEEDBACK_UNITS
from auvms_drake.studies.ranking import TASK_AXES
from auvms_drake.simulate import _install_divergence_monitor
from auvms_drake.physics.current import OceanCurrent3D
from auvms_drake.physics.disturbance import BodyWrench, constant_world_wrench
from auvms_drake.vehicle.model import MODELS_DIR, hold_torques, level_trim
from auvms_drake.vehicle.scenario import Box, Coefficients, Cylinder, Ellipsoid, Sphere, VehicleScenario
from auvms_drake.physics.sensors import StateSensors, channel_kinds
from auvms_drake.physics.spatial_forces import sum_spatial_forces
from auvms_drake.physics.thruster_layout import Thruster
from auvms_drake.physics.thrusters import Thrusters
from auvms_drake.water.body import HydroBody


@dc.dataclass
class VehicleSimulation:
    """The built diagram and what reads it (see the module docstring)."""

    scenario: VehicleScenario
    diagram: object
    simulator: Simulator
    plant: object
    thrusters: object
    sensors: StateSensors
    water: object
    hydro_bodies: list
    trim: tuple  # (float volume m^3, p_BoT_B) of the trim float; (0, 0) without one
    loggers: dict
    layout: "PlantLayout"
    x0: np.ndarray
    control: object = None  # no controller sub-diagram (open loop); as BuiltSimulation


@dc.dataclass
class PlantLayout:
    """Where the vehicle and the joints sit in the plant's q and v, and every name."""

    q_names: list
    v_names: list
    q_units: list
    v_units: list
    vehicle_q: slice  # [qw, qx, qy, qz, x, y, z] of the vehicle
    vehicle_v: slice  # [wx, wy, wz, vx, vy, vz] of the vehicle (in W)
    joint_q: list  # indices of every other position
    joint_v: list
    thruster_names: list
    actuator_names: list
    actuator_units: list
    tool_frame: str


_UNITS = {
    "quat": "unitless", "position": "m", "attitude": "rad", "joint_angle": "rad",
    "angular_rate": "rad_per_s", "linear_rate": "m_per_s", "joint_rate": "rad_per_s",
}


# ---------------------------------------------------------------- model
def add_model(plant, model_cfg) -> list:
    """Parses model_cfg.file into `plant` (not finalized); ScenarioError in one line if it fails."""
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(MODELS_DIR / "package.xml"))
    for i, xml in enumerate(model_cfg.package_xmls):
        if not pathlib.Path(xml).is_file():
            raise ScenarioError(f"scenario key 'model.package_xmls[{i}]' = '{xml}': no such file")
        parser.package_map().AddPackageXml(str(xml))
    source = model_cfg.file
    try:
        if "://" in source:
            return parser.AddModels(url=source)
        if not pathlib.Path(source).is_file():
            raise ScenarioError(f"scenario key 'model.file' = '{source}': no such file (a URDF/SDF path or a package:// URL)")
        return parser.AddModels(file_name=str(source))
    except ScenarioError:
        raise
    except Exception as e:  # Drake's parser: multi-line messages
        first = " ".join(str(e).split())[:300]
        raise ScenarioError(f"scenario key 'model.file' = '{source}': the model cannot be parsed: {first}") from None


def plant_layout(plant, scenario: VehicleScenario) -> PlantLayout:
    """Indices and names of a finalized plant for the scenario; ScenarioError if the model
    does not fit it (no such body or frame, the vehicle not the one floating body)."""
    name = scenario.model.vehicle_body
    if not plant.HasBodyNamed(name):
        raise ScenarioError(f"scenario key 'model.vehicle_body' = '{name}': the model has no body named so")
    body = plant.GetBodyByName(name)
    floating = [plant.get_body(i).name() for i in plant.GetFloatingBaseBodies()]
    if floating != [name]:
        raise ScenarioError(
            f"scenario key 'model.vehicle_body' = '{name}': it must be the model's one free-floating body "
            f"(floating bodies: {floating or 'none'})"
        )
    tool = scenario.model.tool_frame
    if tool and not plant.HasFrameNamed(tool):
        raise ScenarioError(f"scenario key 'model.tool_frame' = '{tool}': the model has no frame named so")
    q0, v0 = body.floating_positions_start(), body.floating_velocities_start_in_v()
    q_kinds, v_kinds = channel_kinds(plant)
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]
    return PlantLayout(
        q_names=list(plant.GetPositionNames(add_model_instance_prefix=False)),
        v_names=list(plant.GetVelocityNames(add_model_instance_prefix=False)),
        q_units=[_UNITS[k] for k in q_kinds], v_units=[_UNITS[k] for k in v_kinds],
        vehicle_q=slice(q0, q0 + 7), vehicle_v=slice(v0, v0 + 6),
        joint_q=[i for i in range(plant.num_positions()) if not q0 <= i < q0 + 7],
        joint_v=[i for i in range(plant.num_velocities()) if not v0 <= i < v0 + 6],
        thruster_names=[u.name for u in scenario.thrusters.units],
        actuator_names=[a.name() for a in actuators],
        actuator_units=["N" if a.joint().type_name() == "prismatic" else "Nm" for a in actuators],
        tool_frame=tool,
    )


# ---------------------------------------------------------------- water
def hydro_body(cfg, rho) -> HydroBody:
    """One scenario water entry as a water.HydroBody (coefficients given or from a shape)."""
    from auvms_drake.water import shapes

    if isinstance(cfg, Coefficients):
        return HydroBody(
            body=cfg.body, volume=cfg.volume, p_BoBc_B=np.array(cfg.p_BoBc_B), p_BoBr_B=np.array(cfg.p_BoBr_B),
            added_mass=_square6(cfg.added_mass), linear_damping=_square6(cfg.linear_damping),
            quadratic_damping=np.array(cfg.quadratic_damping),
        )
    if isinstance(cfg, Cylinder):
        return shapes.cylinder(cfg.body, cfg.radius, cfg.length, rho=rho, drag_coefficient=cfg.drag_coefficient,
                               axial_drag_coefficient=cfg.axial_drag_coefficient, p_BoC_B=cfg.p_BoC_B, axis_B=cfg.axis_B)
    if isinstance(cfg, Sphere):
        return shapes.sphere(cfg.body, cfg.radius, rho=rho, drag_coefficient=cfg.drag_coefficient, p_BoC_B=cfg.p_BoC_B)
    if isinstance(cfg, Box):
        return shapes.box(cfg.body, cfg.size, rho=rho, drag_coefficient=cfg.drag_coefficient, p_BoC_B=cfg.p_BoC_B)
    if isinstance(cfg, Ellipsoid):
        return shapes.ellipsoid(cfg.body, cfg.semi_axes, rho=rho, drag_coefficients=cfg.drag_coefficients, p_BoC_B=cfg.p_BoC_B)
    raise TypeError(f"unknown water body entry {type(cfg).__name__}")


def _square6(values):
    a = np.asarray(values, dtype=float)
    return np.diag(a) if a.size == 6 else a.reshape(6, 6)


def hydro_bodies(plant, water_cfg, trim=(0.0, np.zeros(3)), vehicle_body="") -> list:
    """The scenario's water bodies, entries for one body combined, the trim float merged into
    the vehicle's (volume and centre of buoyancy). ScenarioError naming the entry if bad."""
    from auvms_drake.water import shapes

    by_body = {}
    for i, cfg in enumerate(water_cfg.bodies):
        key = f"water.bodies[{i}]"
        if not plant.HasBodyNamed(cfg.body):
            raise ScenarioError(f"scenario key '{key}.body' = '{cfg.body}': the model has no body named so")
        try:
            by_body.setdefault(cfg.body, []).append(hydro_body(cfg, water_cfg.density).validated())
        except ValueError as e:
            raise ScenarioError(f"scenario key '{key}': {e}") from None
    volume, p_BoT_B = float(trim[0]), np.asarray(trim[1], dtype=float)
    if volume > 0:
        float_part = HydroBody(body=vehicle_body, volume=volume, p_BoBc_B=p_BoT_B, p_BoBr_B=np.zeros(3))
        by_body.setdefault(vehicle_body, []).append(float_part.validated())
    bodies = []
    for name, parts in by_body.items():
        try:
            bodies.append(parts[0] if len(parts) == 1 else shapes.combine(name, parts))
        except ValueError as e:
            raise ScenarioError(f"scenario key 'water.bodies' (body '{name}'): {e}") from None
    return bodies


def scenario_water_bodies(plant, scenario: VehicleScenario, q0, layout: "PlantLayout"):
    """(water bodies, trim) of the scenario on a finalized plant: its water entries, with the
    trim float of vehicle.model.level_trim merged into the vehicle when water.trim_float
    (sized at q0 with the vehicle level); ([], (0, 0)) without water."""
    if not scenario.water.enabled:
        return [], (0.0, np.zeros(3))
    bodies, trim = hydro_bodies(plant, scenario.water), (0.0, np.zeros(3))
    if scenario.water.trim_float:
        try:
            trim = level_trim(plant, _level(q0, layout), bodies, scenario.water.density,
                              vehicle_body=scenario.model.vehicle_body)
        except ValueError as e:
            raise ScenarioError(f"scenario key 'water.trim_float' = true: {e}; set it to false") from None
        bodies = hydro_bodies(plant, scenario.water, trim, scenario.model.vehicle_body)
    return bodies, trim


def scenario_plant(scenario: VehicleScenario):
    """(plant, layout, q0, water bodies) of a scenario, without a diagram: a finalized
    continuous MultibodyPlant of its model, where it sits in q and v, its initial positions
    and its water bodies with the trim float (for tests, benchmarks and analysis)."""
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    add_model(plant, scenario.model)
    plant.Finalize()
    layout = plant_layout(plant, scenario)
    q0, _ = initial_state(plant, layout, scenario)
    bodies, _ = scenario_water_bodies(plant, scenario, q0, layout)
    return plant, layout, q0, bodies


# ---------------------------------------------------------------- initial state
def initial_state(plant, layout: PlantLayout, scenario: VehicleScenario):
    """(q0, v0) from scenario.initial; ScenarioError if a list does not fit the plant."""
    init = scenario.initial
    nq_joints, nv_joints = len(layout.joint_q), len(layout.joint_v)
    for key, values, n, names in (("joint_positions", init.joint_positions, nq_joints, [layout.q_names[i] for i in layout.joint_q]),
                                  ("joint_velocities", init.joint_velocities, nv_joints, [layout.v_names[i] for i in layout.joint_v])):
        if len(values) != n and not (key == "joint_velocities" and not values):
            raise ScenarioError(
                f"scenario key 'initial.{key}' = {values}: the model has {n} ({', '.join(names) or 'none'})"
            )
    context = plant.CreateDefaultContext()
    q = plant.GetPositions(context)
    q[layout.joint_q] = init.joint_positions
    plant.SetPositions(context, q)
    body = plant.GetBodyByName(scenario.model.vehicle_body)
    X_WB = RigidTransform(RollPitchYaw(init.rpy_WB), np.asarray(init.p_WBo, dtype=float))
    plant.SetFreeBodyPose(context, body, X_WB)
    v = np.zeros(plant.num_velocities())
    if init.joint_velocities:
        v[layout.joint_v] = init.joint_velocities
    plant.SetVelocities(context, v)
    R_WB = X_WB.rotation()
    twist = np.asarray(init.twist_B, dtype=float)
    plant.SetFreeBodySpatialVelocity(context, body, SpatialVelocity(R_WB @ twist[3:], R_WB @ twist[:3]))
    return plant.GetPositions(context), plant.GetVelocities(context)


def _level(q, layout):
    """q with the vehicle's attitude level (identity quaternion), for the trim float."""
    q = np.array(q)
    q[layout.vehicle_q.start:layout.vehicle_q.start + 4] = [1.0, 0.0, 0.0, 0.0]
    return q


# ---------------------------------------------------------------- the diagram
def _thruster_units(scenario):
    return [Thruster(u.name, u.body, np.array(u.p_BoT_B, dtype=float), np.array(u.axis_B, dtype=float),
                     u.max_forward, u.max_reverse, u.time_constant, u.moment_ratio) for u in scenario.thrusters.units]


def _sized(values, n, key, what):
    if len(values) != n:
        raise ScenarioError(f"scenario key '{key}' = {list(values)}: expected {n} values ({what})")
    return np.asarray(values, dtype=float)


def build_vehicle_simulation(scenario: VehicleScenario, meshcat=None, controller: str = "none") -> VehicleSimulation:
    """The diagram of the module docstring in an initialized-ready Simulator.

    controller: "none" (the open-loop commands) or one of the paper's laws, whose controller
    sub-diagram (vehicle/closed_loop.py) then commands the thrusters' wrench and the joints.

    meshcat: also a MeshcatVisualizer in the diagram (scripts/example_bluerov2_open_loop.py);
    its 32 Hz publish events cut the integrator's steps, so the CLI records through a
    separate visualization-only diagram instead (docs/visualization.md)."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    add_model(plant, scenario.model)
    plant.Finalize()
    plant.set_name("plant")
    layout = plant_layout(plant, scenario)
    q0, v0 = initial_state(plant, layout, scenario)
    na = plant.num_actuators()
    n_act = ", ".join(layout.actuator_names) or "none"
    rho = scenario.water.density

    for i, unit in enumerate(scenario.thrusters.units):
        if not plant.HasBodyNamed(unit.body):
            raise ScenarioError(f"scenario key 'thrusters.units[{i}].body' = '{unit.body}': the model has no body named so")
    disturbance = scenario.disturbance
    if disturbance.frame != "none" and not plant.HasBodyNamed(disturbance.body):
        raise ScenarioError(f"scenario key 'disturbance.body' = '{disturbance.body}': the model has no body named so")

    # water bodies (validated now, so that a bad entry is named before anything is built)
    bodies, trim = scenario_water_bodies(plant, scenario, q0, layout)

    # the controller (closed loop), or the constant commands (open loop)
    command = scenario.open_loop
    control = None
    if controller != "none":
        from auvms_drake.vehicle.closed_loop import make_vehicle_controller

        control = make_vehicle_controller(scenario, controller, lambda p: add_model(p, scenario.model), bodies, q0)
        builder.AddSystem(control.diagram)
    units = _thruster_units(scenario)
    thrusters = builder.AddSystem(Thrusters(plant, units, command="wrench" if control else command.thruster_command))
    if control is not None:
        # Sampled and held in C++ (as the planar diagram): the integrator's stages between
        # samples never call the Python controller.
        # A fused controller holds its outputs in discrete state itself.
        wrench_port = control.diagram.GetOutputPort("body_wrench_B")
        if not control.holds_its_outputs:
            wrench_hold = builder.AddSystem(ZeroOrderHold(scenario.controller.period, 6))
            wrench_hold.set_name("body_wrench_hold")
            builder.Connect(wrench_port, wrench_hold.get_input_port())
            wrench_port = wrench_hold.get_output_port()
        builder.Connect(wrench_port, thrusters.GetInputPort("wrench_B"))
    elif command.thruster_command == "thrust":
        source = ConstantVectorSource(_sized(command.thrust, len(units), "open_loop.thrust", "one per thruster"))
        builder.AddSystem(source)
        builder.Connect(source.get_output_port(), thrusters.GetInputPort("thrust_command"))
    else:
        source = builder.AddSystem(ConstantVectorSource(np.asarray(command.wrench_B, dtype=float)))
        builder.Connect(source.get_output_port(), thrusters.GetInputPort("wrench_B"))
    if control is None:
        source.set_name("thruster_command")
    builder.Connect(plant.get_body_poses_output_port(), thrusters.GetInputPort("body_poses"))
    spatial = [thrusters.GetOutputPort("spatial_forces")]

    # external disturbance
    if disturbance.frame == "world":
        dist = builder.AddSystem(constant_world_wrench(plant, disturbance.body, disturbance.wrench, disturbance.p_BoQ_B))
        dist.set_name("disturbance_world_wrench")
        spatial.append(dist.get_output_port())
    elif disturbance.frame == "body":
        dist = builder.AddSystem(BodyWrench(plant, disturbance.body, np.asarray(disturbance.p_BoQ_B, dtype=float)))
        wrench = builder.AddSystem(ConstantVectorSource(np.asarray(disturbance.wrench, dtype=float)))
        wrench.set_name("disturbance_wrench_B")
        builder.Connect(wrench.get_output_port(), dist.GetInputPort("wrench_B"))
        builder.Connect(plant.get_body_poses_output_port(), dist.GetInputPort("body_poses"))
        spatial.append(dist.GetOutputPort("spatial_forces"))
    spatial_port = sum_spatial_forces(builder, spatial)

    current = builder.AddSystem(OceanCurrent3D(scenario.current))
    current.set_name("current")

    # joint torques: given, or the constant hold at the initial configuration
    joint_port = None
    if na and control is not None:
        joint_port = control.diagram.GetOutputPort("joint_torques")
        if not control.holds_its_outputs:
            torque_hold = builder.AddSystem(ZeroOrderHold(scenario.controller.period, na))
            torque_hold.set_name("joint_torque_hold")
            builder.Connect(joint_port, torque_hold.get_input_port())
            joint_port = torque_hold.get_output_port()
    elif na:
        if command.joint_torques:
            torques = _sized(command.joint_torques, na, "open_loop.joint_torques", f"one per actuator: {n_act}")
        elif scenario.water.enabled:
            torques = hold_torques(plant, q0, bodies, rho)
        else:
            torques = np.zeros(na)  # free fall: gravity moves no joint relative to the vehicle
        joint_command = builder.AddSystem(ConstantVectorSource(torques))
        joint_command.set_name("joint_torque_command")
        joint_port = joint_command.get_output_port()
    if na:
        limits = scenario.model.joint_effort_limits
        if limits:
            limit = _sized(limits, na, "model.joint_effort_limits", f"one per actuator: {n_act}")
            saturation = builder.AddSystem(Saturation(-limit, limit))
            saturation.set_name("joint_torque_limits")
            builder.Connect(joint_port, saturation.get_input_port())
            joint_port = saturation.get_output_port()
    elif command.joint_torques:
        raise ScenarioError(f"scenario key 'open_loop.joint_torques' = {command.joint_torques}: the model has no actuators")

    water = None
    if scenario.water.enabled:
        from auvms_drake.water import add_water

        water = add_water(builder, plant, bodies, rho=rho, current_W=current.get_output_port(),
                          applied_spatial_force=spatial_port, actuation=joint_port,
                          fused=scenario.water.implementation == "fused")
    else:
        builder.Connect(spatial_port, plant.get_applied_spatial_force_input_port())
        if joint_port is not None:
            builder.Connect(joint_port, plant.get_actuation_input_port())

    try:
        sensors = builder.AddSystem(StateSensors(plant, scenario.sensors))
    except ValueError as e:
        raise ScenarioError(f"scenario key 'sensors': {e}") from None
    sensors.set_name("sensors")
    builder.Connect(plant.get_state_output_port(), sensors.GetInputPort("state"))
    if control is not None:
        builder.Connect(sensors.GetOutputPort("q_measured"), control.diagram.GetInputPort("q_measured"))
        builder.Connect(sensors.GetOutputPort("v_measured"), control.diagram.GetInputPort("v_measured"))

    period = scenario.log_period
    ports = {
        "state": plant.get_state_output_port(),
        "q_measured": sensors.GetOutputPort("q_measured"),
        "v_measured": sensors.GetOutputPort("v_measured"),
        "thrust": thrusters.GetOutputPort("thrust"),
        "thrust_command": thrusters.GetOutputPort("thrust_command_saturated"),
        "current": current.GetOutputPort("velocity_W"),
    }
    if control is not None or command.thruster_command == "wrench":
        ports["saturation_scale"] = thrusters.GetOutputPort("saturation_scale")
    if control is not None:
        # Held too (as the planar diagram's diagnostics_hold): a logger reading the controller
        # after the sample's updates would run the Python controller a second time per sample.
        ports["diagnostics"] = control.diagram.GetOutputPort("diagnostics")
        if not control.holds_its_outputs:
            diag_hold = builder.AddSystem(ZeroOrderHold(scenario.controller.period, 3 * control.m))
            diag_hold.set_name("diagnostics_hold")
            builder.Connect(ports["diagnostics"], diag_hold.get_input_port())
            ports["diagnostics"] = diag_hold.get_output_port()
        ports["wrench_command_B"] = wrench_port
    if joint_port is not None:
        ports["joint_torque"] = joint_port
    loggers = {}
    for name, port in ports.items():
        loggers[name] = LogVectorOutput(port, builder, period)
        loggers[name].set_name(f"log_{name}")
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, MeshcatVisualizerParams(publish_period=1 / 32))

    diagram = builder.Build()
    diagram.set_name(f"vehicle_simulation_{scenario.name}")
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    context = simulator.get_mutable_context()
    diagram.SetRandomContext(context, RandomGenerator(scenario.seed))
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), np.concatenate([q0, v0]))
    x0 = np.concatenate([q0, v0])
    sensors.set_initial_state(context, x0)
    _install_divergence_monitor(simulator, plant)
    return VehicleSimulation(scenario, diagram, simulator, plant, thrusters, sensors, water, bodies, trim, loggers, layout, x0,
                             control)


# ---------------------------------------------------------------- logs
def vehicle_timeseries(sim: VehicleSimulation) -> dict:
    """The logged signals, one row per sample, and what is derived from them:

    t (s); q, v (the plant's state, q_names / v_names); q_measured, v_measured; p_WBo (m)
    and rpy_WB (rad) of the vehicle; nu_B = [u, v, w, p, q, r], its body velocity in B;
    p_WT (m), the tool tip in W (with a tool frame); thrust (delivered) and thrust_command
    (after the allocation and limits), N per thruster; saturation_scale (wrench command);
    joint_torque (applied, after the limits); current (m/s, in W). Name arrays: q_names,
    v_names, joint_q_names, joint_v_names, thruster_names, actuator_names, and the units
    of q, v and the joint torques (q_units, v_units, actuator_units); thrust limits:
    thrust_max_forward, thrust_max_reverse (N).
    """
    context = sim.simulator.get_context()
    logs = {name: logger.FindLog(context) for name, logger in sim.loggers.items()}
    t = logs["state"].sample_times()
    n = min(log.num_samples() for log in logs.values())  # loggers of one period share sample times
    data = {name: log.data().T[:n] for name, log in logs.items()}
    plant, layout = sim.plant, sim.layout
    nq = plant.num_positions()
    state = data.pop("state")
    q, v = state[:, :nq], state[:, nq:]
    series = {"t": t[:n], "q": q, "v": v}
    series["q_measured"], series["v_measured"] = data.pop("q_measured"), data.pop("v_measured")
    motion = _vehicle_motion(plant, layout, sim.scenario.model.vehicle_body, q, v)
    R_WT = motion.pop("R_WT", None)
    series.update(motion)
    series.update(data)
    if "saturation_scale" in series:
        series["saturation_scale"] = series["saturation_scale"][:, 0]
    if sim.control is not None:
        # As the planar series (simulate.timeseries): the controller's held signals, the
        # tool point as the task's end effector and the desired path at the log times.
        m = sim.control.m
        diag = series.pop("diagnostics")
        series["tau_ct"], series["feedback"], series["tau_dis_hat"] = diag[:, :m], diag[:, m:2 * m], diag[:, 2 * m:]
        series["ee"] = series["p_WT"][:, :m]
        if m == 6:  # the pose task: [p_WT; phi_W], phi_W measured from the held R_WD as the task does
            R_WD = sim.control.model.task.R_WD
            phi = np.array([R_WD @ rotation_vector(R_WD.T @ R) for R in R_WT])
            series["ee"] = np.hstack((series["p_WT"], phi))
        series["ee_desired"] = sim.control.trajectory.sample(series["t"])[0]
        series["controller_name"] = np.array(sim.control.law)
    series.update(
        q_names=np.array(layout.q_names), v_names=np.array(layout.v_names),
        joint_q_names=np.array([layout.q_names[i] for i in layout.joint_q]),
        joint_v_names=np.array([layout.v_names[i] for i in layout.joint_v]),
        thruster_names=np.array(layout.thruster_names), actuator_names=np.array(layout.actuator_names),
        q_units=np.array(layout.q_units), v_units=np.array(layout.v_units), actuator_units=np.array(layout.actuator_units),
        thrust_max_forward=np.array([u.max_forward for u in sim.scenario.thrusters.units]),
        thrust_max_reverse=np.array([u.max_reverse for u in sim.scenario.thrusters.units]),
    )
    return series


def _vehicle_motion(plant, layout, vehicle_body, q, v):
    """p_WBo, rpy_WB, nu_B and (with a tool frame) p_WT per sample, by Drake's kinematics."""
    context = plant.CreateDefaultContext()
    body = plant.GetBodyByName(vehicle_body)
    tool = plant.GetFrameByName(layout.tool_frame) if layout.tool_frame else None
    world = plant.world_frame()
    rows = len(q)
    p_WBo, rpy, nu_B, p_WT = np.empty((rows, 3)), np.empty((rows, 3)), np.empty((rows, 6)), np.empty((rows, 3))
    R_WT = np.empty((rows, 3, 3))
    for k in range(rows):
        plant.SetPositions(context, q[k])
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        R_BW = X_WB.rotation().inverse()
        p_WBo[k] = X_WB.translation()
        rpy[k] = RollPitchYaw(X_WB.rotation()).vector()
        w_WB, v_WBo = v[k, layout.vehicle_v][:3], v[k, layout.vehicle_v][3:]
        nu_B[k, :3], nu_B[k, 3:] = R_BW @ v_WBo, R_BW @ w_WB
        if tool is not None:
            X_WT = tool.CalcPoseInWorld(context).GetAsMatrix34()
            p_WT[k], R_WT[k] = X_WT[:, 3], X_WT[:, :3]
    out = {"p_WBo": p_WBo, "rpy_WB": rpy, "nu_B": nu_B}
    if tool is not None:
        out["p_WT"], out["R_WT"] = p_WT, R_WT
    return out


# Each time series' CSV columns (unit last); the names come from the plant and the scenario.
_FIXED_COLUMNS = {
    "t": ["t_s"],
    "p_WBo": ["vehicle_x_m", "vehicle_y_m", "vehicle_z_m"],
    "rpy_WB": ["vehicle_roll_rad", "vehicle_pitch_rad", "vehicle_yaw_rad"],
    "nu_B": ["u_m_per_s", "v_m_per_s", "w_m_per_s", "p_rad_per_s", "q_rad_per_s", "r_rad_per_s"],
    "p_WT": ["tool_x_m", "tool_y_m", "tool_z_m"],
    "saturation_scale": ["saturation_scale_unitless"],
    "current": ["current_x_m_per_s", "current_y_m_per_s", "current_z_m_per_s"],
}
SERIES_ORDER = ("t", "q", "v", "q_measured", "v_measured", "p_WBo", "rpy_WB", "nu_B", "p_WT", "thrust",
                "thrust_command", "saturation_scale", "joint_torque", "current",
                "ee_desired", "tau_ct", "feedback", "tau_dis_hat", "wrench_command_B")
# The closed loop's channels, per task axis (x, y, z): name stem and unit.
_TASK_COLUMNS = {"ee_desired": ("tool_desired_{}", "m"), "tau_ct": ("task_force_{}", "N"),
                 "feedback": ("feedback_{}", None), "tau_dis_hat": ("disturbance_estimate_{}", "N")}


# A rotational task axis (the pose task's rx, ry, rz) has the rotational unit of a
# translational one: an orientation error in rad, a task force in N m.
_ROTATIONAL_UNITS = {"m": "rad", "m_per_s": "rad_per_s", "m_per_s2": "rad_per_s2", "N": "Nm"}


def task_axis_columns(stem: str, unit: str, m: int) -> list:
    """Column names stem.format(axis) + unit for m task axes (x, y, z, then rx, ry, rz in
    their rotational units)."""
    return [f"{stem.format(a)}_{unit if k < 3 else _ROTATIONAL_UNITS[unit]}" for k, a in enumerate(TASK_AXES[:m])]


def series_columns(series: dict) -> dict:
    """{channel: [column names]} for every time series of `series` (names from the series'
    own name arrays, so the columns match the plant that made it)."""
    q_names, v_names = [str(s) for s in series["q_names"]], [str(s) for s in series["v_names"]]
    thrusters, actuators = [str(s) for s in series["thruster_names"]], [str(s) for s in series["actuator_names"]]
    q_units, v_units = [str(s) for s in series["q_units"]], [str(s) for s in series["v_units"]]
    columns = dict(_FIXED_COLUMNS)
    columns["q"] = [f"{n}_{u}" for n, u in zip(q_names, q_units)]
    columns["v"] = [f"{n}_{u}" for n, u in zip(v_names, v_units)]
    columns["q_measured"] = [f"{n}_meas_{u}" for n, u in zip(q_names, q_units)]
    columns["v_measured"] = [f"{n}_meas_{u}" for n, u in zip(v_names, v_units)]
    columns["thrust"] = [f"{n}_N" for n in thrusters]
    columns["thrust_command"] = [f"{n}_command_N" for n in thrusters]
    columns["joint_torque"] = [f"{n}_{u}" for n, u in zip(actuators, (str(s) for s in series["actuator_units"]))]
    for name, (stem, unit) in _TASK_COLUMNS.items():
        if name in series:
            if name == "feedback":  # S has the unit of what it stands for in each law
                unit = FEEDBACK_UNITS[str(series["controller_name"])]
            columns[name] = task_axis_columns(stem, unit, series[name].shape[1])
    columns["wrench_command_B"] = [f"wrench_command_{a}" for a in ("X_N", "Y_N", "Z_N", "K_Nm", "M_Nm", "N_Nm")]
    return {name: columns[name] for name in SERIES_ORDER if name in series}


# ---------------------------------------------------------------- metrics
def vehicle_metrics(series: dict, wall_time: float, duration: float) -> dict:
    """What a reader checks first in an open-loop 3-D run (units in METRIC_UNITS)."""
    speed = np.linalg.norm(series["nu_B"][:, :3], axis=1)
    path = np.sum(np.linalg.norm(np.diff(series["p_WBo"], axis=0), axis=1)) if len(series["t"]) > 1 else 0.0
    metrics = {
        "duration_s": duration,
        "wall_time_s": wall_time,
        "realtime_factor": duration / wall_time if wall_time > 0 else math.inf,
        "samples": int(len(series["t"])),
        "q_names": [str(s) for s in series["q_names"]],
        "final_q": series["q"][-1].tolist(),
        "v_names": [str(s) for s in series["v_names"]],
        "final_v": series["v"][-1].tolist(),
        "vehicle_start_W": series["p_WBo"][0].tolist(),
        "vehicle_end_W": series["p_WBo"][-1].tolist(),
        "vehicle_path_length": float(path),
        "final_rpy_WB": series["rpy_WB"][-1].tolist(),
        "final_nu_B": series["nu_B"][-1].tolist(),
        "max_vehicle_speed": float(speed.max()),
        "thruster_names": [str(s) for s in series["thruster_names"]],
        "max_abs_thrust": np.abs(series["thrust"]).max(axis=0).tolist(),
    }
    if "p_WT" in series:
        metrics["tool_start_W"], metrics["tool_end_W"] = series["p_WT"][0].tolist(), series["p_WT"][-1].tolist()
    if "saturation_scale" in series:
        metrics["saturated_fraction"] = float(np.mean(series["saturation_scale"] < 1.0))
    if "joint_torque" in series:
        metrics["actuator_names"] = [str(s) for s in series["actuator_names"]]
        metrics["max_abs_joint_torque"] = np.abs(series["joint_torque"]).max(axis=0).tolist()
    return metrics


METRIC_UNITS = {
    "duration_s": "s",
    "wall_time_s": "s",
    "realtime_factor": "simulated s per wall-clock s",
    "samples": "count",
    "q_names": "names of final_q's entries (the plant's positions)",
    "final_q": "per q_names: unitless (quaternion), m (position), rad (joint angle)",
    "v_names": "names of final_v's entries (the plant's velocities)",
    "final_v": "per v_names: rad/s (angular, in W for the vehicle), m/s (linear, in W), rad/s (joint)",
    "vehicle_start_W": "[m, m, m], p_WBo in W (z up)",
    "vehicle_end_W": "[m, m, m], p_WBo in W (z up)",
    "vehicle_path_length": "m (sum of the distances between logged positions)",
    "final_rpy_WB": "[rad, rad, rad] roll, pitch, yaw (R_WB = Rz Ry Rx)",
    "final_nu_B": "[m/s, m/s, m/s, rad/s, rad/s, rad/s] u, v, w, p, q, r in B",
    "max_vehicle_speed": "m/s (|v_WBo|, through the ground, not the water)",
    "thruster_names": "names of max_abs_thrust's entries",
    "max_abs_thrust": "N per thruster (delivered)",
    "tool_start_W": "[m, m, m], p_WT in W",
    "tool_end_W": "[m, m, m], p_WT in W",
    "saturated_fraction": "fraction of samples with the allocation scaled down (0..1)",
    "actuator_names": "names of max_abs_joint_torque's entries",
    "max_abs_joint_torque": "N m per actuator (N for a prismatic joint), applied",
    "controller": "name of the control law",
    "scenario_kind": "the scenario schema (vehicle3d)",
    "trim_float_volume": "m^3 (the massless trim float on the vehicle; 0 without one)",
    "trim_float_p_BoT_B": "[m, m, m] where the trim float's buoyancy acts, in B",
}


__all__ = [
    "VehicleSimulation", "PlantLayout", "add_model", "plant_layout", "hydro_bodies", "initial_state",
    "build_vehicle_simulation", "vehicle_timeseries", "series_columns", "vehicle_metrics", "METRIC_UNITS",
]
