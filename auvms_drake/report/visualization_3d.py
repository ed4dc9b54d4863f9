"""The Meshcat recording of a 3-D vehicle run, replayed from its logged series.

As for the planar run (visualization.py, docs/visualization.md), nothing visual is in the
simulated diagram: a visualization-only diagram, a plant and SceneGraph loaded from the
scenario's own model file with a MeshcatVisualizer, is posed from the logged q sample by
sample (ForcedPublish) while Meshcat records; it is never simulated.

Besides the model's own geometry (the vehicle and its arm, as the URDF draws them) the scene
has an orange arrow per thruster, a child of the body that carries it, at the thruster's
point and along its axis, 1 m per 25 N (backwards for reverse thrust); a cyan arrow for the
current, above the vehicle, 2.5 m per m/s; the tool tip's path (red) and the vehicle's (blue),
each appearing as it is travelled; a seabed 1 m below the lowest point of the run, with a 1 m
grid.
"""

from __future__ import annotations

import html
import math

import numpy as np

from auvms_drake.report.visualization import (
    CURRENT_M_PER_MPS,
    DESIRED_POINT_RGBA,
    DESIRED_RGBA,
    CURRENT_RGBA,
    RECORDING_FPS,
    SEABED_GRID_RGBA,
    SEABED_RGBA,
    THRUST_RGBA,
    WATER_BOTTOM,
    WATER_TOP,
    _add_arrow,
    _grid_segments,
    _Keys,
    _rgba,
    _three_quaternion,
    legend_box,
    page,
    publish_replay,
    start_meshcat,
)

TOOL_PATH = "/tool-tip path (red line)"
VEHICLE_PATH = "/vehicle path (blue line)"
DESIRED_PATH_3D = "/desired tool path (green line)"
DESIRED_POINT_3D = "/desired tool point (green ball)"
CURRENT_ARROW = "/current (cyan arrow, 1 m = 0.4 m per s)"
SEABED = "/seabed (1 m grid)"
TOOL_RGBA = (1.0, 0.2, 0.2, 1.0)
VEHICLE_RGBA = (0.35, 0.6, 1.0, 0.9)
SEABED_CLEARANCE = 1.0  # m below the lowest point of the run
CURRENT_ABOVE = 0.45  # m above the vehicle origin
CAMERA_OFFSET = (-0.7, -2.0, 0.7)  # m from the vehicle's start, in W: from the side, a little behind
# A thrust arrow is 1 m long at 25 N: twice the planar scale, because the BlueROV2 (0.46 m) is
# half the planar hull and its thrusts in a slow run are a few newtons.
THRUST_M_PER_N = 0.04


class Scene3D:
    """The scenario's model in Meshcat, posed from given positions (never simulated).

    Thrust arrows are children of each carrying body's Meshcat frame, so they move with it.
    """

    def __init__(self, meshcat, scenario, series):
        from pydrake.geometry import Box, MeshcatVisualizer, MeshcatVisualizerParams
        from pydrake.math import RigidTransform, RotationMatrix
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
        from pydrake.systems.framework import DiagramBuilder

        from auvms_drake.vehicle.simulation import add_model
        from auvms_drake.physics.thruster_layout import frame_with_z_along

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
        q = np.asarray(series["q"])
        self.plant.SetPositions(self.plant_context, q[0])
        self.diagram.ForcedPublish(self.context)  # loads the geometry (not recorded)

        self.thrust_paths = []
        for unit in scenario.thrusters.units:
            body = self.plant.GetBodyByName(unit.body)
            model = self.plant.GetModelInstanceName(body.model_instance())
            body_path = f"/drake/{params.prefix}/{model}/{body.name()}"
            if not meshcat.HasPath(body_path):
                raise RuntimeError(f"Meshcat has no frame {body_path} for the thrust arrows")
            path = f"{body_path}/thrust {unit.name} (orange, 1 m = {1 / THRUST_M_PER_N:g} N)"
            R_BP = RotationMatrix(frame_with_z_along(unit.axis_B))
            meshcat.SetTransform(path, RigidTransform(R_BP, np.asarray(unit.p_BoT_B, dtype=float)))
            _add_arrow(meshcat, path, THRUST_RGBA, 0.008, 0.022)
            self.thrust_paths.append(f"{path}/arrow")
        _add_arrow(meshcat, CURRENT_ARROW, CURRENT_RGBA, 0.012, 0.03)

        meshcat.SetProperty("/Background", "top_color", WATER_TOP)
        meshcat.SetProperty("/Background", "bottom_color", WATER_BOTTOM)
        meshcat.SetProperty("/Grid", "visible", False)
        meshcat.SetProperty("/Axes", "visible", False)
        lowest = min(np.min(series["p_WBo"][:, 2]), np.min(series["p_WT"][:, 2]) if "p_WT" in series else math.inf)
        self.seabed_z = float(np.floor(lowest - SEABED_CLEARANCE))
        centre = np.round(series["p_WBo"][0])
        meshcat.SetObject(f"{SEABED}/sand", Box(60.0, 60.0, 0.02), _rgba(SEABED_RGBA))
        meshcat.SetTransform(SEABED, RigidTransform([centre[0], centre[1], self.seabed_z - 0.01]))
        start, end = _grid_segments(12)
        meshcat.SetLineSegments(f"{SEABED}/grid", start, end, 1.0, _rgba(SEABED_GRID_RGBA))
        self.has_desired = "ee_desired" in series  # closed loop: the tool's desired path
        if self.has_desired:
            from pydrake.geometry import Sphere

            # The tool point's columns (a pose task adds its orientation error after them).
            meshcat.SetLine(DESIRED_PATH_3D, np.asarray(series["ee_desired"][:, :3], dtype=float).T, 6.0, _rgba(DESIRED_RGBA))
            meshcat.SetObject(DESIRED_POINT_3D, Sphere(0.02), _rgba(DESIRED_POINT_RGBA))
        target = np.asarray(series["p_WBo"][0], dtype=float)
        meshcat.SetCameraPose(target + np.array(CAMERA_OFFSET), target)

    def show(self, t, q, thrust, current, p_WBo, keys: _Keys, desired=None):
        """Poses everything at time t into Meshcat's animation (Meshcat must be recording)."""
        from pydrake.math import RotationMatrix

        from auvms_drake.physics.thruster_layout import frame_with_z_along

        self.context.SetTime(float(t))
        self.plant.SetPositions(self.plant_context, q)
        self.diagram.ForcedPublish(self.context)
        speed = float(np.linalg.norm(current))
        R = RotationMatrix(frame_with_z_along(current)) if speed > 1e-12 else RotationMatrix()
        keys.set(CURRENT_ARROW, "position", [p_WBo[0], p_WBo[1], p_WBo[2] + CURRENT_ABOVE], t)
        keys.set(CURRENT_ARROW, "quaternion", _three_quaternion(R), t)
        keys.set(f"{CURRENT_ARROW}/arrow", "scale", [1.0, 1.0, CURRENT_M_PER_MPS * speed], t)
        for path, f in zip(self.thrust_paths, thrust):
            keys.set(path, "scale", [1.0, 1.0, THRUST_M_PER_N * f], t)
        if desired is not None:
            keys.set(DESIRED_POINT_3D, "position", [float(x) for x in desired[:3]], t)

    def trace_piece(self, root, name, points, rgba):
        if len(points) >= 2:
            self.meshcat.SetLine(f"{root}/{name}", np.asarray(points, dtype=float).T, 2.0, _rgba(rgba))


def record_replay_3d(scene: Scene3D, series, fps: float = RECORDING_FPS):
    """Replays the logged series into scene.meshcat's animation and publishes it (through
    visualization.publish_replay: every k-th logged sample, the paths in 1 s pieces)."""
    traces = [(VEHICLE_PATH, series["p_WBo"], VEHICLE_RGBA)]
    if "p_WT" in series:
        traces.append((TOOL_PATH, series["p_WT"], TOOL_RGBA))
    colour = {root: rgba for root, _, rgba in traces}

    def show(time, i, keys):
        desired = series["ee_desired"][i] if scene.has_desired else None
        scene.show(time, series["q"][i], series["thrust"][i], series["current"][i], series["p_WBo"][i], keys, desired)

    publish_replay(scene.meshcat, series["t"], [(root, points) for root, points, _ in traces],
                   lambda root, name, points: scene.trace_piece(root, name, points, colour[root]), show, fps)


def _legend(scenario, controller, series, scene) -> str:
    rows = []

    def row(swatch, text):
        rows.append(f'<div class="row">{swatch}<span>{text}</span></div>')

    if "p_WT" in series:
        row('<i class="line"></i>', f"tool-tip path ({html.escape(scenario.model.tool_frame)}), drawn as travelled")
    if "ee_desired" in series:
        row('<i class="line desired"></i>', "desired tool path (green line) and the desired point now (green ball)")
    row('<i class="line vehicle"></i>', "vehicle origin's path")
    n = len(scenario.thrusters.units)
    row('<i class="arrow thrust"></i>', f"thrust of each of the {n} thrusters, along its axis (1 m = {1 / THRUST_M_PER_N:g} N)")
    speed = float(np.max(np.linalg.norm(np.asarray(series["current"]), axis=1)))
    row('<i class="arrow current"></i>', f"ocean current (1 m = {1 / CURRENT_M_PER_MPS:g} m/s; up to {speed:.2f} m/s here)")
    row('<i class="grid"></i>', f"seabed at z = {scene.seabed_z:g} m, 1 m grid")
    duration = float(series["t"][-1])
    return legend_box(f"<b>{html.escape(controller)}</b> on <b>{html.escape(scenario.name)}</b> (3-D), {duration:g} s", rows)


_VEHICLE_STYLE = ("<style>#auvms-legend .vehicle { background: rgb(89, 153, 255); } "
                  "#auvms-legend .desired { background: rgb(77, 255, 102); }</style>")


def recording_html_3d(scenario, controller: str, series, meshcat=None) -> str:
    """The self-contained recording page of a 3-D run, replayed from its logged series."""
    scene = Scene3D(meshcat or start_meshcat(), scenario, series)
    record_replay_3d(scene, series)
    title = f"auvms {controller} on {scenario.name} (3-D): tool path red, vehicle path blue, thrust orange, current cyan"
    return page(scene.meshcat.StaticHtml(), title, _VEHICLE_STYLE + _legend(scenario, controller, series, scene))


__all__ = ["Scene3D", "record_replay_3d", "recording_html_3d"]
