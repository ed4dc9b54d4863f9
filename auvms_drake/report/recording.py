"""Meshcat views of a run, kept out of the simulated diagram: a recording and a live view.

Nothing here is added to the diagram that is simulated. A MeshcatVisualizer inside it
declares a publish event every 1/32 s, and Drake's Simulator ends an integration step at
every event time, so the fixed 10 ms RK3 steps were cut at 0.03125 s, 0.0625 s, ... and the
numbers changed (measured: 256 steps instead of 200 in 2 s, q off by 8e-6 m). Instead
(docs/visualization.md):

- `Scene` is a visualization-only diagram: a plant and SceneGraph parsed from the
  scenario's own model file with a MeshcatVisualizer, never simulated. `Scene.show` poses it
  from given values and calls ForcedPublish; the thrust and current arrows, the paths and
  the desired point are plain Meshcat objects beside it.
- `recording_html` replays a run's logged series through a Scene while Meshcat records and
  returns a self-contained page: underwater styling, a legend, the animation controls open.
- `LiveView` shows the run while it is simulated, from the Simulator's monitor (called after
  every step; it only reads the context), at most LIVE_FPS frames per simulated and per
  wall-clock second.

What the scene draws, for any model: the model's own geometry; an orange arrow per
thruster, a child of the body that carries it, at the thruster's point along its axis
(backwards for reverse thrust; 2 m at the largest thrust limit); a cyan arrow for the
current above the vehicle; the desired tool path and the desired point now (green), the
tool's path (red) and, in 3-D, the vehicle origin's (blue), each appearing as it is
travelled; a seabed with a 1 m grid below the run. A vehicle on a planar base moves in its
plane: its paths are flat ribbons (a wide band for the desired one) and its hull casts a
shadow on the seabed.
"""

from __future__ import annotations

import html
import math
import time

import numpy as np

from auvms_drake.report.meshcat_tools import (
    RECORDING_FPS, WATER_BOTTOM, WATER_TOP, Keys, add_arrow, grid_segments, legend_box, page, publish_replay, rgba,
    ribbon, start_meshcat, three_quaternion,
)

LIVE_FPS = 32  # live frames per simulated second
THRUST_ARROW_M = 2.0  # m: a thrust arrow's length at the largest thrust limit
CURRENT_M_PER_MPS = 2.5  # the current arrow is 1 m long at 0.4 m/s
CURRENT_ABOVE = 0.45  # m above the vehicle origin
SEABED_CLEARANCE = 1.2  # m below the lowest point of the run

DESIRED_RGBA = (0.3, 1.0, 0.4, 0.6)
DESIRED_POINT_RGBA = (0.35, 1.0, 0.45, 1.0)
TOOL_RGBA = (1.0, 0.2, 0.2, 1.0)
VEHICLE_RGBA = (0.35, 0.6, 1.0, 0.9)
SHADOW_RGBA = (0.0, 0.0, 0.0, 0.35)
THRUST_RGBA = (1.0, 0.5, 0.05, 1.0)
CURRENT_RGBA = (0.55, 0.95, 1.0, 0.85)
SEABED_RGBA = (0.55, 0.52, 0.40, 1.0)
SEABED_GRID_RGBA = (0.36, 0.35, 0.27, 1.0)
# A planar run's paths: a band and a narrow strip on it, slightly apart in height.
DESIRED_Z, ACTUAL_Z = -0.01, 0.01
DESIRED_WIDTH, ACTUAL_WIDTH = 0.07, 0.02
PIN_HEIGHT = 0.18  # m, the planar desired point's marker
PLANAR_ARROW_Z = 0.2  # planar thrust arrows above the hull's centre plane (above its top)
CAMERA_OFFSET = {"planar": (-1.2, -2.2, 2.2), "floating": (-0.7, -2.0, 0.7)}  # m from the start, in W

# Scene-tree names: in a live view (no legend page) they are the legend.
DESIRED_PATH = "/desired tool path (green)"
TOOL_PATH = "/tool path (red line)"
VEHICLE_PATH = "/vehicle path (blue line)"
DESIRED_POINT = "/desired tool point now (green)"
CURRENT_ARROW = "/current (cyan arrow, 1 m = 0.4 m per s)"
SEABED = "/seabed (1 m grid)"


class Scene:
    """The scenario's model in Meshcat, posed from given positions (never simulated).

    desired: the desired tool path (N x 2 or 3, W), or None; p_WBo, p_WT: the vehicle's and
    the tool's logged (or expected) positions, which place the seabed and the camera."""

    def __init__(self, meshcat, scenario, desired=None, p_WBo=None, p_WT=None):
        from pydrake.geometry import Box, Cylinder, MeshcatVisualizer, MeshcatVisualizerParams, Sphere
        from pydrake.math import RigidTransform, RotationMatrix
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
        from pydrake.systems.framework import DiagramBuilder

        from auvms_drake.physics.thruster_layout import frame_with_z_along
        from auvms_drake.simulation.plant_model import add_model, initial_state, plant_layout

        self.meshcat = meshcat
        builder = DiagramBuilder()
        self.plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
        add_model(self.plant, scenario.model)
        self.plant.Finalize()
        params = MeshcatVisualizerParams()
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.layout = plant_layout(self.plant, scenario)
        self.q0, _ = initial_state(self.plant, self.layout, scenario)
        self.planar = self.layout.base.kind == "planar"
        self.plant.SetPositions(self.plant_context, self.q0)
        self.diagram.ForcedPublish(self.context)  # loads the geometry (not recorded)
        self.tool = self.plant.GetFrameByName(self.layout.tool_frame) if self.layout.tool_frame else None

        units = scenario.thrusters.units
        largest = max((max(u.max_forward, u.max_reverse) for u in units if math.isfinite(max(u.max_forward, u.max_reverse))), default=50.0)
        self.thrust_m_per_n = THRUST_ARROW_M / largest
        self.thrust_paths = []
        for unit in units:
            body = self.plant.GetBodyByName(unit.body)
            model = self.plant.GetModelInstanceName(body.model_instance())
            body_path = f"/drake/{params.prefix}/{model}/{body.name()}"
            if not meshcat.HasPath(body_path):
                raise RuntimeError(f"Meshcat has no frame {body_path} for the thrust arrows")
            path = f"{body_path}/thrust {unit.name} (orange, 1 m = {1 / self.thrust_m_per_n:.3g} N)"
            p = np.asarray(unit.p_BoT_B, dtype=float) + ([0.0, 0.0, PLANAR_ARROW_Z] if self.planar else 0.0)
            meshcat.SetTransform(path, RigidTransform(RotationMatrix(frame_with_z_along(unit.axis_B)), p))
            add_arrow(meshcat, path, THRUST_RGBA, 0.018 if self.planar else 0.008, 0.045 if self.planar else 0.022)
            self.thrust_paths.append(f"{path}/arrow")
        add_arrow(meshcat, CURRENT_ARROW, CURRENT_RGBA, 0.022 if self.planar else 0.012, 0.055 if self.planar else 0.03)

        meshcat.SetProperty("/Background", "top_color", WATER_TOP)
        meshcat.SetProperty("/Background", "bottom_color", WATER_BOTTOM)
        meshcat.SetProperty("/Grid", "visible", False)
        meshcat.SetProperty("/Axes", "visible", False)
        p_WBo0 = self.plant.EvalBodyPoseInWorld(self.plant_context, self.plant.GetBodyByName(self.layout.vehicle_body)).translation()
        tool0 = self.tool.CalcPoseInWorld(self.plant_context).translation() if self.tool is not None else p_WBo0
        heights = [p_WBo0[2], tool0[2]] + [float(np.min(a[:, 2])) for a in (p_WBo, p_WT) if a is not None and a.shape[1] == 3]
        self.seabed_z = float(np.floor(min(heights))) - SEABED_CLEARANCE
        centre = np.round(tool0 if self.planar else p_WBo0)
        meshcat.SetObject(f"{SEABED}/sand", Box(60.0, 60.0, 0.02), rgba(SEABED_RGBA))  # its edge lies beyond the fog
        meshcat.SetTransform(SEABED, RigidTransform([centre[0], centre[1], self.seabed_z - 0.01]))
        start, end = grid_segments(12)
        meshcat.SetLineSegments(f"{SEABED}/grid", start, end, 1.0, rgba(SEABED_GRID_RGBA))
        if self.planar:
            # The hull's shadow on the seabed: a depth cue that costs the recording nothing.
            body = self.plant.GetBodyByName(self.layout.vehicle_body)
            body_path = f"/drake/{params.prefix}/{self.plant.GetModelInstanceName(body.model_instance())}/{body.name()}"
            meshcat.SetObject(f"{body_path}/shadow", Box(0.85, 0.3, 0.005), rgba(SHADOW_RGBA))
            meshcat.SetTransform(f"{body_path}/shadow", RigidTransform([0.0, 0.0, self.seabed_z + 0.02]))

        self.has_desired = desired is not None
        if self.has_desired:
            desired = np.asarray(desired, dtype=float)
            if self.planar:
                band = ribbon(desired[:, :2], DESIRED_WIDTH, DESIRED_Z)
                if band is not None:
                    meshcat.SetTriangleMesh(DESIRED_PATH, *band, rgba(DESIRED_RGBA))
                # A pin: seen even where the tool covers the point it should be at.
                meshcat.SetObject(f"{DESIRED_POINT}/head", Sphere(0.025), rgba(DESIRED_POINT_RGBA))
                meshcat.SetTransform(f"{DESIRED_POINT}/head", RigidTransform([0.0, 0.0, PIN_HEIGHT]))
                meshcat.SetObject(f"{DESIRED_POINT}/stem", Cylinder(0.006, PIN_HEIGHT), rgba(DESIRED_POINT_RGBA))
                meshcat.SetTransform(f"{DESIRED_POINT}/stem", RigidTransform([0.0, 0.0, 0.5 * PIN_HEIGHT]))
            else:
                meshcat.SetLine(DESIRED_PATH, desired[:, :3].T, 6.0, rgba(DESIRED_RGBA))
                meshcat.SetObject(DESIRED_POINT, Sphere(0.02), rgba(DESIRED_POINT_RGBA))
        target = np.array([0.5 * (p_WBo0[0] + tool0[0]), 0.5 * (p_WBo0[1] + tool0[1]), 0.0]) if self.planar else p_WBo0
        meshcat.SetCameraPose(target + np.array(CAMERA_OFFSET["planar" if self.planar else "floating"]), target)
        self.show(0.0, self.q0, np.zeros(len(self.thrust_paths)), np.zeros(3), desired[0] if self.has_desired else None)

    def tool_point(self, q) -> np.ndarray:
        """p_WT at positions q (the vehicle origin without a tool frame)."""
        self.plant.SetPositions(self.plant_context, q)
        if self.tool is None:
            return self.plant.EvalBodyPoseInWorld(self.plant_context, self.plant.GetBodyByName(self.layout.vehicle_body)).translation()
        return self.tool.CalcPoseInWorld(self.plant_context).translation()

    def show(self, t, q, thrust, current, desired=None, keys: Keys | None = None):
        """Poses everything at time t: live, or, with `keys`, into Meshcat's animation
        (Meshcat must be recording; t is then the time in the recording)."""
        from pydrake.math import RigidTransform, RotationMatrix

        from auvms_drake.physics.thruster_layout import frame_with_z_along

        self.context.SetTime(float(t))
        self.plant.SetPositions(self.plant_context, q)
        self.diagram.ForcedPublish(self.context)
        p_WBo = self.plant.EvalBodyPoseInWorld(self.plant_context, self.plant.GetBodyByName(self.layout.vehicle_body)).translation()
        current = np.asarray(current, dtype=float)
        speed = float(np.linalg.norm(current))
        R = RotationMatrix(frame_with_z_along(current)) if speed > 1e-12 else RotationMatrix()
        where = [float(p_WBo[0]), float(p_WBo[1]), float(p_WBo[2]) + CURRENT_ABOVE]
        scales = [(p, self.thrust_m_per_n * f) for p, f in zip(self.thrust_paths, thrust)]
        scales.append((f"{CURRENT_ARROW}/arrow", CURRENT_M_PER_MPS * speed))
        point = None
        if self.has_desired and desired is not None:
            point = [float(desired[0]), float(desired[1]), DESIRED_Z if self.planar else float(desired[2])]
        if keys is not None:
            t = float(t)
            keys.set(CURRENT_ARROW, "position", where, t)
            keys.set(CURRENT_ARROW, "quaternion", three_quaternion(R), t)
            if point is not None:
                keys.set(DESIRED_POINT, "position", point, t)
            for path, s in scales:
                keys.set(path, "scale", [1.0, 1.0, s], t)
            return
        # Live: Meshcat's "position"/"scale" properties would replace three.js's vectors in
        # the browser; transforms (a 4x4 one carries a scale) are safe.
        meshcat = self.meshcat
        meshcat.SetTransform(CURRENT_ARROW, RigidTransform(R, where))
        if point is not None:
            meshcat.SetTransform(DESIRED_POINT, RigidTransform(point))
        for path, s in scales:
            meshcat.SetTransform(path, np.diag([1.0, 1.0, s if abs(s) > 1e-6 else 1e-6, 1.0]))

    def trace_piece(self, root, name, points, color):
        """One piece of a travelled path: a narrow strip in a planar run, a line in 3-D."""
        points = np.asarray(points, dtype=float)
        if self.planar:
            strip = ribbon(points[:, :2], ACTUAL_WIDTH, ACTUAL_Z)
            if strip is not None:
                self.meshcat.SetTriangleMesh(f"{root}/{name}", *strip, rgba(color))
        elif len(points) >= 2:
            self.meshcat.SetLine(f"{root}/{name}", points.T, 2.0, rgba(color))


def _traces(scene: Scene, series):
    """(root, points, colour) of every travelled path of a series."""
    traces = []
    if not scene.planar:
        traces.append((VEHICLE_PATH, series["p_WBo"], VEHICLE_RGBA))
    if "p_WT" in series:
        traces.append((TOOL_PATH, series["p_WT"], TOOL_RGBA))
    return traces


def record_replay(scene: Scene, series, fps: float = RECORDING_FPS):
    """Replays the logged series into scene.meshcat's animation and publishes it (every k-th
    logged sample; the paths appear in 1 s pieces as they are travelled)."""
    for root in (TOOL_PATH, VEHICLE_PATH):
        scene.meshcat.Delete(root)  # a live view's pieces; the recording draws its own
    traces = _traces(scene, series)
    colour = {root: c for root, _, c in traces}
    desired = series.get("ee_desired")
    zeros = np.zeros((len(series["t"]), 0))
    thrust = series.get("thrust", zeros)

    def show(time_, i, keys):
        scene.show(time_, series["q"][i], thrust[i], series["current"][i], desired[i] if desired is not None else None, keys)

    publish_replay(scene.meshcat, series["t"], [(root, points) for root, points, _ in traces],
                   lambda root, name, points: scene.trace_piece(root, name, points, colour[root]), show, fps)


def _legend(scenario, controller, series, scene) -> str:
    rows = []

    def row(swatch, text):
        rows.append(f'<div class="row">{swatch}<span>{text}</span></div>')

    if scene.has_desired:
        row('<i class="band"></i>' if scene.planar else '<i class="line desired"></i>', "desired tool path")
        row('<i class="dot"></i>', "desired point now" + (" (green pin)" if scene.planar else " (green ball)"))
    if "p_WT" in series:
        row('<i class="line"></i>', f"tool path ({html.escape(scenario.model.tool_frame)}), drawn as travelled")
    if not scene.planar:
        row('<i class="line vehicle"></i>', "vehicle origin's path")
    n = len(scenario.thrusters.units)
    if n:
        row('<i class="arrow thrust"></i>', f"thrust of each of the {n} thrusters, along its axis (1 m = {1 / scene.thrust_m_per_n:.3g} N)")
    speed = float(np.max(np.linalg.norm(np.asarray(series["current"]), axis=1)))
    row('<i class="arrow current"></i>', f"ocean current (1 m = {1 / CURRENT_M_PER_MPS:g} m/s; up to {speed:.2f} m/s here)")
    row('<i class="grid"></i>', f"seabed at z = {scene.seabed_z:g} m, 1 m grid")
    duration = float(series["t"][-1])
    return legend_box(f"<b>{html.escape(controller)}</b> on <b>{html.escape(scenario.name)}</b>, {duration:g} s", rows)


def recording_html(scenario, controller: str, series, meshcat=None, scene: Scene | None = None) -> str:
    """The self-contained recording page of a run, replayed from its logged series.

    meshcat: a live view's server (it then shows the replay too); scene: a live view's
    scene (reused); a silent server otherwise."""
    if scene is None:
        scene = Scene(meshcat or start_meshcat(), scenario, series.get("ee_desired"), series["p_WBo"], series.get("p_WT"))
    record_replay(scene, series)
    title = f"auvms {controller} on {scenario.name}: desired path green, tool red, thrust orange, current cyan"
    return page(scene.meshcat.StaticHtml(), title, _legend(scenario, controller, series, scene))


class LiveView:
    """A live Meshcat view of a run, drawn from the Simulator's monitor.

    Pass it as `build_simulation(..., watch=live_view)`: called with the BuiltSimulation it
    returns the function the monitor calls with the root context after every step. That
    function only reads (the positions, and the thrust and current outputs, which the next
    step evaluates at the same context anyway), so the run is the same with or without it.
    It draws at most LIVE_FPS frames per simulated second and per wall-clock second (a run
    at 40x real time is not sent 1,300 frames a second).
    """

    def __init__(self, meshcat, scenario, controller: str):
        self.meshcat = meshcat
        self.scenario, self.controller = scenario, controller
        self.scene = None  # made on the first call, from the built simulation's trajectory
        self.frames = 0  # frames drawn (for tests and curiosity)

    def __call__(self, sim):
        station = sim.station
        trajectory = sim.control.trajectory if sim.control is not None else None
        desired = None
        if trajectory is not None:
            desired = trajectory.sample(np.arange(0.0, self.scenario.duration + 0.05, 0.05))[0]
        self.scene = Scene(self.meshcat, self.scenario, desired)
        outputs = station.outputs
        thrust_port, current_port = outputs.get("thrust"), outputs["current_W"]
        plant = station.plant
        period = 1.0 / LIVE_FPS
        contexts = []  # found on the first call (the root context does not exist yet)
        state = {"next": 0.0, "wall": -math.inf, "piece": 0, "piece_start": 0.0}
        trace = []
        scene = self.scene
        no_thrust = np.zeros(0)

        def step(context):
            t = context.get_time()
            if t < state["next"] - 1e-9:
                return
            state["next"] = (math.floor(t / period + 1e-9) + 1) * period
            if not contexts:
                contexts.extend(s.GetMyContextFromRoot(context) for s in (plant, current_port.get_system()))
                contexts.append(thrust_port.get_system().GetMyContextFromRoot(context) if thrust_port is not None else None)
            q = plant.GetPositions(contexts[0])
            trace.append(scene.tool_point(q))
            now = time.perf_counter()
            if now - state["wall"] < 0.9 * period:
                return
            state["wall"] = now
            point = trajectory.floats(t)[:3] if trajectory is not None else None
            thrust = thrust_port.Eval(contexts[2]) if thrust_port is not None else no_thrust
            scene.show(t, q, thrust, current_port.Eval(contexts[1]), point)
            self.meshcat.SetSimulationTime(t)
            self.frames += 1
            if t - state["piece_start"] >= 0.5 and len(trace) >= 2:
                scene.trace_piece(TOOL_PATH, f"live{state['piece']:05d}", np.array(trace), TOOL_RGBA)
                state["piece"] += 1
                state["piece_start"] = t
                del trace[:-1]

        return step


__all__ = ["Scene", "record_replay", "recording_html", "LiveView", "start_meshcat"]
