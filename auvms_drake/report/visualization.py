"""Meshcat views of a run, kept out of the simulated diagram: a live view and a recording.

Nothing here is added to the diagram that is simulated. A MeshcatVisualizer inside it
declares a publish event every 1/32 s, and Drake's Simulator ends an integration step at
every event time, so the fixed 10 ms RK3 steps were cut at 0.03125 s, 0.0625 s, ... and
the numbers changed (measured: 256 steps instead of 200 in 2 s, q off by 8e-6 m; a no-op
system publishing at 1/32 s does the same, a MeshcatVisualizer publishing at 10 ms does
not). Instead (docs/visualization.md):

- `Scene` is a visualization-only diagram: a plant and SceneGraph loaded from the same
  URDF with a MeshcatVisualizer, never simulated. `Scene.show` poses it from given values
  and calls ForcedPublish; the thruster and current arrows, the paths and the desired
  point are plain Meshcat objects beside it.
- `LiveView` shows the run while it is simulated, from the Simulator's monitor (called
  after every step; it only reads the context), at most LIVE_FPS frames per simulated
  and per wall-clock second.
- `recording_html` replays a run's logged series through a Scene while Meshcat records,
  and returns a self-contained page: underwater styling, a legend, the animation
  controls open.
"""

from __future__ import annotations

import contextlib
import html
import logging
import math
import time

import numpy as np

RECORDING_FPS = 20  # frames per recorded second (Meshcat interpolates between them)
LIVE_FPS = 32  # live frames per simulated second
THRUST_M_PER_N = 0.02  # a thrust arrow is 1 m long at 50 N
CURRENT_M_PER_MPS = 2.5  # the current arrow is 1 m long at 0.4 m/s
TRACE_CHUNK_S = 1.0  # the actual path appears in pieces of this many seconds

# Colours (r, g, b, a).
DESIRED_RGBA = (0.3, 1.0, 0.4, 0.6)
DESIRED_POINT_RGBA = (0.35, 1.0, 0.45, 1.0)
ACTUAL_RGBA = (1.0, 0.2, 0.2, 1.0)
SHADOW_RGBA = (0.0, 0.0, 0.0, 0.35)
THRUST_RGBA = (1.0, 0.5, 0.05, 1.0)
CURRENT_RGBA = (0.55, 0.95, 1.0, 0.85)
SEABED_RGBA = (0.55, 0.52, 0.40, 1.0)
SEABED_GRID_RGBA = (0.36, 0.35, 0.27, 1.0)
WATER_TOP = [0.07, 0.36, 0.50]
WATER_BOTTOM = [0.02, 0.17, 0.26]
FOG_HEX = 0x0E4A63  # close to the background just above the horizon

SEABED_DEPTH = 1.2  # m below the vehicle's plane
GRID_HALF_WIDTH = 12  # m of 1 m grid around the start, on a larger seabed
ARROW_Z = 0.2  # thrust arrows drawn this far above the hull's centre plane (above its top)
CURRENT_Z = 0.45  # the current arrow, above the vehicle
DESIRED_Z, ACTUAL_Z = -0.01, 0.01  # the two paths slightly apart in height
DESIRED_WIDTH, ACTUAL_WIDTH = 0.07, 0.02  # m: a band, and a narrow strip on it
CAMERA_OFFSET = (-1.2, -2.2, 2.2)  # m from the vehicle at the start
PIN_HEIGHT = 0.18  # m, the desired point's marker

# Scene-tree names: in a live view (no legend page) they are the legend.
DESIRED_PATH = "/desired path (green band)"
ACTUAL_PATH = "/actual path (red line)"
DESIRED_POINT = "/desired point (green pin)"
CURRENT_ARROW = "/current (cyan arrow, 1 m = 0.4 m per s)"
SEABED = "/seabed (1 m grid)"


@contextlib.contextmanager
def _quiet_drake_log():
    """Drake's Meshcat logs 'Meshcat listening for connections at ...' at INFO when it
    starts; pydrake forwards spdlog to the Python logger 'drake', whose level it syncs."""
    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        yield
    finally:
        logger.setLevel(level)


def start_meshcat(live: bool = False):
    """A Meshcat server on localhost, started without a log line.

    live: on Drake's usual port (the first free one from 7000), so that a browser tab left
    open reconnects on the next run; otherwise on any free port (for a recording only).
    """
    from pydrake.geometry import Meshcat, MeshcatParams

    params = MeshcatParams(host="localhost") if live else MeshcatParams(host="localhost", port=0)
    with _quiet_drake_log():
        return Meshcat(params)


def _rgba(values):
    from pydrake.geometry import Rgba

    return Rgba(*values)


def _points(xy, z):
    step = max(1, len(xy) // 4000)  # a few thousand vertices read as a smooth curve
    xy = np.asarray(xy)[::step]
    return np.vstack([xy[:, 0], xy[:, 1], np.full(len(xy), z)])


def _axis_to_direction(angle):
    """Rotation taking +z (the arrows' axis) to the horizontal direction `angle` (rad)."""
    from pydrake.math import RollPitchYaw, RotationMatrix

    return RotationMatrix(RollPitchYaw(0.0, 0.0, angle)) @ RotationMatrix.MakeYRotation(math.pi / 2)


def _add_arrow(meshcat, path, rgba, shaft_radius, head_radius):
    """A unit arrow along +z at `path`/arrow (shaft 0-0.75, head 0.75-1): scaling that
    node in z by s draws an arrow of length s, pointing backwards when s < 0."""
    from pydrake.geometry import Cylinder, MeshcatCone
    from pydrake.math import RigidTransform, RollPitchYaw

    meshcat.SetObject(f"{path}/arrow/shaft", Cylinder(shaft_radius, 0.75), _rgba(rgba))
    meshcat.SetTransform(f"{path}/arrow/shaft", RigidTransform([0.0, 0.0, 0.375]))
    # MeshcatCone has its apex at the origin and opens along +z: flip it onto the tip.
    meshcat.SetObject(f"{path}/arrow/head", MeshcatCone(0.25, head_radius, head_radius), _rgba(rgba))
    meshcat.SetTransform(f"{path}/arrow/head", RigidTransform(RollPitchYaw(math.pi, 0.0, 0.0), [0.0, 0.0, 1.0]))


class _Keys:
    """Property keys for a recording, without repeating a value that did not change
    (the last key before each change is kept, so interpolation stays flat in between).

    Values are rounded to 0.1 mm / 1e-4, far below what a viewer can see."""

    def __init__(self, meshcat):
        self.meshcat = meshcat
        self.last = {}  # (path, property) -> (time, value, was_sent)

    def set(self, path, prop, value, t):
        value = [round(float(v), 4) for v in value]
        prev = self.last.get((path, prop))
        if prev is not None and prev[1] == value:
            self.last[(path, prop)] = (t, value, False)
            return
        if prev is not None and not prev[2]:
            self.meshcat.SetProperty(path, prop, prev[1], prev[0])
        self.meshcat.SetProperty(path, prop, value, t)
        self.last[(path, prop)] = (t, value, True)

    def flush(self):
        for (path, prop), (t, value, sent) in self.last.items():
            if not sent:
                self.meshcat.SetProperty(path, prop, value, t)


def _grid_segments(half_width, z=0.04):
    """A 1 m grid over +/- half_width as 1 m segments (start, end: 3 x N). Short
    segments, because a line that passes behind the camera is dropped by some WebGL
    renderers (headless Chromium's), taking its visible part with it."""
    a = np.arange(-half_width, half_width + 0.5, 1.0)
    lines, along = np.meshgrid(a, a[:-1], indexing="ij")
    lines, along = lines.ravel(), along.ravel()
    z = np.full(lines.size, z)
    start = np.hstack([np.vstack([lines, along, z]), np.vstack([along, lines, z])])
    end = np.hstack([np.vstack([lines, along + 1.0, z]), np.vstack([along + 1.0, lines, z])])
    return start, end


def _ribbon(xy, width, z):
    """A flat strip `width` wide along a polyline (N x 2) at height z: (vertices 3 x M,
    faces 3 x K). Meshcat's lines are 1 px wide in most browsers; a strip has a width."""
    xy = np.asarray(xy, dtype=float)
    step = max(1, len(xy) // 3000)
    xy = np.vstack([xy[::step], xy[-1:]])
    keep = np.r_[True, np.hypot(*np.diff(xy, axis=0).T) > 1e-6]  # a hold repeats points
    xy = xy[keep]
    if len(xy) < 2:
        return None
    tangent = np.gradient(xy, axis=0)
    tangent /= np.maximum(np.hypot(tangent[:, 0], tangent[:, 1]), 1e-12)[:, None]
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]]) * (0.5 * width)
    left, right = xy + normal, xy - normal
    n = len(xy)
    vertices = np.empty((3, 2 * n))
    vertices[:2, 0::2], vertices[:2, 1::2] = left.T, right.T
    vertices[2] = z
    i = np.arange(n - 1)
    faces = np.hstack([np.vstack([2 * i, 2 * i + 1, 2 * i + 2]), np.vstack([2 * i + 1, 2 * i + 3, 2 * i + 2])])
    return vertices, faces.astype(np.int32)


class Scene:
    """The AUVMS in Meshcat, posed from values given to it (never simulated).

    A plant and SceneGraph from models/auvms_planar.urdf with a MeshcatVisualizer, in a
    diagram of their own; arrows for each thruster of `scenario.thrusters.units` (children
    of the hull's frame, so they move with it) and for the current; the desired path as a
    wide translucent band, the actual one as a narrow strip on top; a seabed with a 1 m
    grid and the hull's shadow.
    """

    def __init__(self, meshcat, scenario, desired_xy=None):
        from pydrake.geometry import Box, Cylinder, MeshcatVisualizer, MeshcatVisualizerParams, Sphere
        from pydrake.math import RigidTransform
        from pydrake.systems.framework import DiagramBuilder

        from auvms_drake.planar.kinematics import forward_kinematics
        from auvms_drake.planar.plant import add_auvms_plant, initial_configuration, rigid_body_params

        self.meshcat = meshcat
        builder = DiagramBuilder()
        self.plant, scene_graph = add_auvms_plant(builder)
        self.params = rigid_body_params(self.plant)
        vis_params = MeshcatVisualizerParams()
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, vis_params)
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.q0 = initial_configuration(scenario.initial, self.params)
        self.ee0 = forward_kinematics(self.q0, self.params)
        self.plant.SetPositions(self.plant_context, self.q0)
        self.diagram.ForcedPublish(self.context)  # loads the geometry (not recorded)

        hull = self.plant.GetBodyByName("hull")
        model = self.plant.GetModelInstanceName(hull.model_instance())
        hull_path = f"/drake/{vis_params.prefix}/{model}/{hull.name()}"
        if not meshcat.HasPath(hull_path):
            raise RuntimeError(f"Meshcat has no frame {hull_path} for the thrust arrows")
        self.thrust_paths = []
        for i, unit in enumerate(scenario.thrusters.units):
            path = f"{hull_path}/thrust T{i + 1} (orange, 1 m = {1 / THRUST_M_PER_N:g} N)"
            x, y = unit.position_B
            meshcat.SetTransform(path, RigidTransform(_axis_to_direction(math.radians(unit.direction_deg)), [x, y, ARROW_Z]))
            _add_arrow(meshcat, path, THRUST_RGBA, 0.018, 0.045)
            self.thrust_paths.append(f"{path}/arrow")
        _add_arrow(meshcat, CURRENT_ARROW, CURRENT_RGBA, 0.022, 0.055)
        # The hull's shadow on the seabed: a depth cue that costs the recording nothing.
        meshcat.SetObject(f"{hull_path}/shadow", Box(0.85, 0.3, 0.005), _rgba(SHADOW_RGBA))
        meshcat.SetTransform(f"{hull_path}/shadow", RigidTransform([0.0, 0.0, -SEABED_DEPTH + 0.02]))

        meshcat.SetProperty("/Background", "top_color", WATER_TOP)
        meshcat.SetProperty("/Background", "bottom_color", WATER_BOTTOM)
        meshcat.SetProperty("/Grid", "visible", False)
        meshcat.SetProperty("/Axes", "visible", False)
        extent = 60.0  # its edge lies beyond the fog
        meshcat.SetObject(f"{SEABED}/sand", Box(extent, extent, 0.02), _rgba(SEABED_RGBA))
        centre = np.round(self.ee0)
        meshcat.SetTransform(SEABED, RigidTransform([centre[0], centre[1], -SEABED_DEPTH - 0.01]))
        start, end = _grid_segments(GRID_HALF_WIDTH)
        meshcat.SetLineSegments(f"{SEABED}/grid", start, end, 1.0, _rgba(SEABED_GRID_RGBA))

        self.has_desired = desired_xy is not None
        if self.has_desired:
            band = _ribbon(desired_xy, DESIRED_WIDTH, DESIRED_Z)
            if band is not None:
                meshcat.SetTriangleMesh(DESIRED_PATH, *band, _rgba(DESIRED_RGBA))
            # A pin: seen even where the end effector covers the point it should be at.
            meshcat.SetObject(f"{DESIRED_POINT}/head", Sphere(0.025), _rgba(DESIRED_POINT_RGBA))
            meshcat.SetTransform(f"{DESIRED_POINT}/head", RigidTransform([0.0, 0.0, PIN_HEIGHT]))
            meshcat.SetObject(f"{DESIRED_POINT}/stem", Cylinder(0.006, PIN_HEIGHT), _rgba(DESIRED_POINT_RGBA))
            meshcat.SetTransform(f"{DESIRED_POINT}/stem", RigidTransform([0.0, 0.0, 0.5 * PIN_HEIGHT]))
        self.frame_on_vehicle()
        # Arrows at rest (zero length) and the current arrow at the vehicle until shown.
        start = desired_xy[0] if self.has_desired else None
        self.show(0.0, self.q0, np.zeros(len(self.thrust_paths)), np.zeros(2), start)

    def frame_on_vehicle(self):
        """Camera behind and above the start, looking at the vehicle and its end effector."""
        hull = self.q0[:2]
        target = np.array([0.5 * (hull[0] + self.ee0[0]), 0.5 * (hull[1] + self.ee0[1]), 0.0])
        self.meshcat.SetCameraPose(target + np.array(CAMERA_OFFSET), target)

    def show(self, t, q, thrust, current, desired=None, keys: _Keys | None = None):
        """Poses everything at time t: live, or, with `keys`, into Meshcat's animation
        (Meshcat must be recording; t is then the time in the recording)."""
        from pydrake.math import RigidTransform

        self.context.SetTime(float(t))
        self.plant.SetPositions(self.plant_context, q)
        self.diagram.ForcedPublish(self.context)
        speed = math.hypot(current[0], current[1])
        heading = math.atan2(current[1], current[0]) if speed > 0 else 0.0
        R_current = _axis_to_direction(heading)
        scales = [(p, THRUST_M_PER_N * f) for p, f in zip(self.thrust_paths, thrust)]
        scales.append((f"{CURRENT_ARROW}/arrow", CURRENT_M_PER_MPS * speed))
        if keys is not None:
            t = float(t)
            keys.set(CURRENT_ARROW, "position", [q[0], q[1], CURRENT_Z], t)
            keys.set(CURRENT_ARROW, "quaternion", _three_quaternion(R_current), t)
            if self.has_desired and desired is not None:
                keys.set(DESIRED_POINT, "position", [desired[0], desired[1], DESIRED_Z], t)
            for path, s in scales:
                keys.set(path, "scale", [1.0, 1.0, s], t)
            return
        # Live: Meshcat's "position"/"scale" properties would replace three.js's vectors
        # in the browser; transforms (a 4x4 one carries a scale) are safe.
        meshcat = self.meshcat
        meshcat.SetTransform(CURRENT_ARROW, RigidTransform(R_current, [q[0], q[1], CURRENT_Z]))
        if self.has_desired and desired is not None:
            meshcat.SetTransform(DESIRED_POINT, RigidTransform([desired[0], desired[1], DESIRED_Z]))
        for path, s in scales:
            meshcat.SetTransform(path, np.diag([1.0, 1.0, s if abs(s) > 1e-6 else 1e-6, 1.0]))

    def trace_piece(self, name, xy):
        """One piece of the actual end-effector path (a narrow strip just above the band)."""
        strip = _ribbon(xy, ACTUAL_WIDTH, ACTUAL_Z)
        if strip is not None:
            self.meshcat.SetTriangleMesh(f"{ACTUAL_PATH}/{name}", *strip, _rgba(ACTUAL_RGBA))


def _three_quaternion(R):
    """[x, y, z, w] of a rotation, the order of three.js's Quaternion."""
    quaternion = R.ToQuaternion()
    return [quaternion.x(), quaternion.y(), quaternion.z(), quaternion.w()]


def publish_replay(meshcat, t, traces, draw_piece, show, fps: float = RECORDING_FPS):
    """Records frames of a logged series into `meshcat`'s animation and publishes it.

    Frames are logged samples (every k-th, k so that the rate is about `fps`), so nothing
    is interpolated here. Each trace (root path, points) is drawn piece by piece, TRACE_CHUNK_S
    long, by draw_piece(root, name, points), and a piece becomes visible once its first
    sample is reached. show(time_in_recording, i, keys) poses frame i. The planar and the
    3-D recordings (visualization_3d.py) both go through here.
    """
    t = np.asarray(t)
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0 / fps
    stride = max(1, int(round(1.0 / (fps * dt))))
    frame_period = stride * dt
    frames = list(range(0, len(t), stride))
    if frames[-1] != len(t) - 1:
        frames.append(len(t) - 1)

    def in_recording(time):
        # Meshcat files a key under frame floor(time * fps): a quarter frame in, so that
        # a sample time a hair below k / fps (0.04 * 29 = 1.1599999) is not filed as k - 1.
        return float(time) + 0.25 * frame_period

    per_piece = max(1, int(round(TRACE_CHUNK_S / dt)))
    pieces = []
    for k, start in enumerate(range(0, len(t) - 1, per_piece)):
        name = f"{k:04d}"
        for root, points in traces:
            draw_piece(root, name, points[start:start + per_piece + 1])
            pieces.append((f"{root}/{name}", float(t[start])))

    meshcat.StartRecording(1.0 / frame_period, set_visualizations_while_recording=False)
    keys = _Keys(meshcat)
    for i in frames:
        show(in_recording(t[i]), i, keys)
    keys.flush()
    for path, since in pieces:
        # A piece shows once its first sample is reached (a discrete track: no fading).
        if since > 0:
            meshcat.SetProperty(path, "visible", False, in_recording(0.0))
        meshcat.SetProperty(path, "visible", True, in_recording(since))
    meshcat.StopRecording()
    meshcat.PublishRecording()


def record_replay(scene: Scene, series, fps: float = RECORDING_FPS):
    """Replays a logged planar series into `scene.meshcat`'s animation and publishes it;
    the actual path appears piece by piece as it is travelled."""
    desired = series.get("ee_desired")
    scene.meshcat.Delete(ACTUAL_PATH)  # a live view's pieces; the recording draws its own

    def show(time, i, keys):
        scene.show(time, series["q"][i], series["thrust"][i], series["current"][i],
                   desired[i] if desired is not None else None, keys)

    publish_replay(scene.meshcat, series["t"], [(ACTUAL_PATH, np.asarray(series["ee"]))],
                   lambda root, name, points: scene.trace_piece(name, points), show, fps)


def _legend(scenario, controller, series, has_desired) -> str:
    rows = []

    def row(swatch, text):
        rows.append(f'<div class="row">{swatch}<span>{text}</span></div>')

    if has_desired:
        row('<i class="band"></i>', "desired end-effector path")
        row('<i class="dot"></i>', "desired point now (green pin)")
    row('<i class="line"></i>', "actual end-effector path (drawn as travelled)")
    row('<i class="arrow thrust"></i>', f"thrust on the hull, per thruster (1 m = {1 / THRUST_M_PER_N:g} N)")
    speed = float(np.max(np.hypot(*np.asarray(series["current"]).T)))
    row('<i class="arrow current"></i>', f"ocean current (1 m = {1 / CURRENT_M_PER_MPS:g} m/s; up to {speed:.2f} m/s here)")
    row('<i class="grid"></i>', f"seabed {SEABED_DEPTH:g} m below, 1 m grid")
    duration = float(series["t"][-1])
    return legend_box(f"<b>{html.escape(controller)}</b> on <b>{html.escape(scenario.name)}</b>, {duration:g} s", rows)


def legend_box(head: str, rows) -> str:
    """The recording page's legend: a head line, the rows, and how to use the controls
    (shared by the planar and the 3-D recordings)."""
    hint = "Animations (top right): play, pause, drag <em>time</em>; drag the view to orbit, scroll to zoom"
    return f'<div id="auvms-legend"><div class="head">{head}</div>{"".join(rows)}<div class="hint">{hint}</div></div>'


_PAGE_STYLE = """
<style>
  #auvms-legend { position: absolute; left: 12px; bottom: 12px; padding: 9px 12px;
    background: rgba(0, 18, 30, 0.72); color: #e6f4f8; font: 13px/1.5 sans-serif;
    border-radius: 6px; pointer-events: none; z-index: 10; }
  #auvms-legend .head { font-size: 14px; margin-bottom: 4px; }
  #auvms-legend .hint { color: #9cc3cf; font-size: 12px; margin-top: 4px; }
  #auvms-legend .row { display: flex; align-items: center; }
  #auvms-legend i { display: inline-block; width: 34px; margin-right: 8px; }
  #auvms-legend .band { height: 9px; background: rgb(165, 222, 150); }  /* as the band shows over sand */
  #auvms-legend .line { height: 3px; background: rgb(255, 56, 56); }
  #auvms-legend .dot { height: 10px; width: 10px; margin: 0 20px 0 12px; border-radius: 5px; background: rgb(89, 255, 115); }
  #auvms-legend .grid { height: 9px; background: repeating-linear-gradient(90deg, #6b664d 0 7px, #4d4d3d 7px 8px); }
  #auvms-legend .arrow { height: 4px; position: relative; }
  #auvms-legend .arrow:after { content: ""; position: absolute; right: -6px; top: -4px;
    border-left: 8px solid; border-top: 6px solid transparent; border-bottom: 6px solid transparent; }
  #auvms-legend .thrust { background: rgb(255, 128, 13); color: rgb(255, 128, 13); }
  #auvms-legend .current { background: rgb(140, 242, 255); color: rgb(140, 242, 255); }
</style>
"""

# After the viewer exists: open the controls (Drake's page starts them closed), fold the
# long scene tree so the Animations folder shows, and add fog (three.js, not in Meshcat's
# API) so that the seabed fades into the water.
_PAGE_SCRIPT = """
<script>
  viewer.gui.open();
  if (viewer.gui.__folders["Scene"]) { viewer.gui.__folders["Scene"].close(); }
  viewer.scene.fog = new MeshCat.THREE.Fog(%(fog)d, %(near)g, %(far)g);
  viewer.set_dirty();
</script>
"""


def page(static_html: str, title: str, legend: str) -> str:
    """Meshcat's StaticHtml with a title, the legend, open controls and fog."""
    marker = '<script id="embedded-json"></script>'
    if marker not in static_html:  # an unknown page layout: add nothing rather than break it
        return static_html
    static_html = static_html.replace("<title>Drake MeshCat</title>", f"<title>{html.escape(title)}</title>", 1)
    extra = _PAGE_STYLE + legend + _PAGE_SCRIPT % {"fog": FOG_HEX, "near": 3.0, "far": 16.0}
    return static_html.replace(marker, extra + marker, 1)


def recording_html(scenario, controller: str, series, meshcat=None, scene: Scene | None = None) -> str:
    """The self-contained recording page of a run, replayed from its logged series.

    meshcat: a live view's server (it then shows the replay too); a silent one otherwise.
    """
    if scene is None:
        scene = Scene(meshcat or start_meshcat(), scenario, series.get("ee_desired"))
    record_replay(scene, series)
    title = f"auvms {controller} on {scenario.name}: desired path green, actual red, thrust orange, current cyan"
    return page(scene.meshcat.StaticHtml(), title, _legend(scenario, controller, series, scene.has_desired))


class LiveView:
    """A live Meshcat view of a run, drawn from the Simulator's monitor.

    Pass it as `build_simulation(..., watch=live_view)`: called with the plant handles it
    returns the function the monitor calls with the root context after every step. That
    function only reads (the positions, and the thrust and current outputs, which the
    next step evaluates at the same context anyway), so the run is the same with or
    without it. It draws at most LIVE_FPS frames per simulated second and per wall-clock
    second (a run at 40x real time is not sent 1,300 frames a second).
    """

    def __init__(self, meshcat, scenario, controller: str):
        from auvms_drake.control.trajectory import Trajectory

        self.meshcat = meshcat
        self.trajectory = Trajectory(scenario.controller.trajectory) if controller != "none" else None
        desired = None
        if self.trajectory is not None:
            desired = self.trajectory.sample(np.arange(0.0, scenario.duration + 0.05, 0.05))[0]
        self.scene = Scene(meshcat, scenario, desired)
        self.frames = 0  # frames drawn (for tests and curiosity)

    def __call__(self, handles):
        from auvms_drake.planar.kinematics import forward_kinematics

        plant, thrusters, current = handles.plant, handles.thrusters, handles.current
        thrust_port, current_port = thrusters.GetOutputPort("thrust"), current.GetOutputPort("velocity_W")
        period = 1.0 / LIVE_FPS
        contexts = []  # found on the first call (the root context does not exist yet)
        state = {"next": 0.0, "wall": -math.inf, "piece": 0, "piece_start": 0.0}
        trace = []

        def step(context):
            t = context.get_time()
            if t < state["next"] - 1e-9:
                return
            state["next"] = (math.floor(t / period + 1e-9) + 1) * period
            if not contexts:
                contexts.extend(s.GetMyContextFromRoot(context) for s in (plant, thrusters, current))
            q = plant.GetPositions(contexts[0])
            trace.append(forward_kinematics(q, self.scene.params))
            now = time.perf_counter()
            if now - state["wall"] < 0.9 * period:
                return
            state["wall"] = now
            desired = self.trajectory.floats(t)[:2] if self.trajectory is not None else None
            self.scene.show(t, q, thrust_port.Eval(contexts[1]), current_port.Eval(contexts[2]), desired)
            self.meshcat.SetSimulationTime(t)
            self.frames += 1
            if t - state["piece_start"] >= 0.5 and len(trace) >= 2:
                self.scene.trace_piece(f"live{state['piece']:05d}", np.array(trace))
                state["piece"] += 1
                state["piece_start"] = t
                del trace[:-1]

        return step
