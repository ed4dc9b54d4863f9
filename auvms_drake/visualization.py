"""Meshcat: a live view while simulating, and a self-contained HTML recording."""

from __future__ import annotations

import numpy as np

RECORDING_FPS = 32


def start_meshcat():
    """A Meshcat server bound to localhost on a free port."""
    from pydrake.geometry import Meshcat, MeshcatParams

    return Meshcat(MeshcatParams(host="localhost", port=0))


def draw_path(meshcat, name: str, xy: np.ndarray, rgba, width=2.0, z=0.15):
    """A polyline of world points (N x 2) at height z, drawn above the vehicle."""
    from pydrake.geometry import Rgba

    if len(xy) < 2:
        return
    step = max(1, len(xy) // 4000)  # a few thousand vertices read as a smooth curve
    pts = np.vstack([xy[::step, 0], xy[::step, 1], np.full(len(xy[::step]), z)])
    meshcat.SetLine(f"/paths/{name}", pts, width, Rgba(*rgba))


def look_down_at(meshcat, xy: np.ndarray):
    """Camera above the workspace, tilted a little, framing the whole planar path."""
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    centre = 0.5 * (lo + hi)
    span = max(float(np.max(hi - lo)), 2.0)
    target = np.array([centre[0], centre[1], 0.0])
    meshcat.SetCameraPose(target + np.array([0.0, -0.6 * span, 1.6 * span]), target)


def recording_html(meshcat, visualizer, ee_xy, ee_desired_xy=None) -> str:
    """Publishes the recorded animation plus paths; returns the static HTML."""
    look_down_at(meshcat, ee_xy if ee_desired_xy is None else np.vstack([ee_xy, ee_desired_xy]))
    draw_path(meshcat, "end_effector", ee_xy, (0.9, 0.15, 0.15, 1.0))
    if ee_desired_xy is not None:
        draw_path(meshcat, "desired", ee_desired_xy, (0.1, 0.6, 0.1, 1.0))
    visualizer.StopRecording()
    visualizer.PublishRecording()
    return meshcat.StaticHtml()
