"""Desired end-effector trajectories mu_d(t) in W, with consistent velocity and acceleration.

Pure numpy. A trajectory is a start point and a list of segments, each lasting `duration`
seconds and starting where the previous one ended:

- Hold: stay put.
- SmoothStep: go to `to` along a straight line with the cubic smooth step
  s(tau) = 3 tau^2 - 2 tau^3 (zero velocity at both ends).
- Arc: turn about `center` by `sweep_deg` (positive counter-clockwise); the angle moves at a
  constant rate ("constant", as the paper's arcs at 3 deg/s) or with the smooth step.
- Waypoints: pass through each knot's `position_W` at its `time` (seconds from the
  segment start, first 0) with a clamped cubic spline: C2 inside, zero velocity at both
  ends.

The paper's trajectory (eqs. 42-43, PAPER.md section 5) is exactly: from (2.5, 0.5) a smooth
step to (2.5, 2.5) in 30 s; a quarter arc about (2.5, 1.7) sweeping +90 deg and one about
(0.9, 1.7) sweeping -90 deg, each at 3 deg/s; smooth steps to (-1.5, 3.0), (-1.5, -0.5)
and back to (2.5, 0.5), 30 s each. The printed coefficients are these smooth steps rounded.
"""


import bisect
import dataclasses as dc
import math
import typing

import numpy as np

from auvms_drake.control.path_samples import SampledPath


@dc.dataclass
class Hold:
    duration: float = 1.0


@dc.dataclass
class SmoothStep:
    to: typing.List[float] = dc.field(default_factory=lambda: [0.0, 0.0])
    duration: float = 1.0


@dc.dataclass
class Arc:
    center: typing.List[float] = dc.field(default_factory=lambda: [0.0, 0.0])
    sweep_deg: float = 90.0
    duration: float = 1.0
    profile: str = "constant"  # or "smooth"


@dc.dataclass
class Knot:
    time: float = 0.0  # s from the segment's start
    position_W: typing.List[float] = dc.field(default_factory=lambda: [0.0, 0.0])


@dc.dataclass
class Waypoints:
    knots: typing.List[Knot] = dc.field(default_factory=lambda: [Knot(0.0), Knot(1.0)])

    @property
    def times(self):
        return [k.time for k in self.knots]

    @property
    def points(self):
        return [k.position_W for k in self.knots]

    @property
    def duration(self) -> float:
        return self.knots[-1].time


Segment = typing.Union[Hold, SmoothStep, Arc, Waypoints]


@dc.dataclass
class TrajectoryConfig:
    """A task-space trajectory: start point and segments (default: the paper's)."""

    start_W: typing.List[float] = dc.field(default_factory=lambda: [2.5, 0.5])
    segments: typing.List[Segment] = dc.field(default_factory=lambda: paper_segments())


def paper_segments():
    return [
        SmoothStep([2.5, 2.5], 30.0),
        Arc([2.5, 1.7], 90.0, 30.0, "constant"),
        Arc([0.9, 1.7], -90.0, 30.0, "constant"),
        SmoothStep([-1.5, 3.0], 30.0),
        SmoothStep([-1.5, -0.5], 30.0),
        SmoothStep([2.5, 0.5], 30.0),
    ]


def smooth_step(tau: float):
    """s, s', s'' of 3 tau^2 - 2 tau^3 on [0, 1] (derivatives in tau)."""
    return 3 * tau * tau - 2 * tau**3, 6 * tau - 6 * tau * tau, 6 - 12 * tau


def _clamped_spline(times, values):
    """Per-interval cubic coefficients (a, b, c, d) of a clamped C2 spline through values."""
    t = np.asarray(times, dtype=float)
    y = np.asarray(values, dtype=float)
    n = len(t) - 1
    h = np.diff(t)
    # Unknowns: slopes m_0..m_n with m_0 = m_n = 0; C2 continuity at interior knots.
    A = np.zeros((n + 1, n + 1))
    r = np.zeros(n + 1)
    A[0, 0] = A[n, n] = 1.0
    for i in range(1, n):
        A[i, i - 1] = 1 / h[i - 1]
        A[i, i] = 2 / h[i - 1] + 2 / h[i]
        A[i, i + 1] = 1 / h[i]
        r[i] = 3 * ((y[i] - y[i - 1]) / h[i - 1] ** 2 + (y[i + 1] - y[i]) / h[i] ** 2)
    m = np.linalg.solve(A, r)
    coeffs = []
    for i in range(n):
        d0 = (y[i + 1] - y[i]) / h[i]
        c2 = (3 * d0 - 2 * m[i] - m[i + 1]) / h[i]
        c3 = (m[i] + m[i + 1] - 2 * d0) / h[i] ** 2
        coeffs.append((y[i], m[i], c2, c3))
    return coeffs


class _Piece:
    """One segment bound to its start point and start time. Evaluates in plain floats:
    the controller calls it at every 10 ms sample."""

    def __init__(self, segment, start, t0):
        self.t0 = t0
        self.duration = float(segment.duration)
        start = np.asarray(start, dtype=float)
        self.kind = type(segment)
        self.start_xy = (float(start[0]), float(start[1]))
        if isinstance(segment, SmoothStep):
            self.end = np.asarray(segment.to, dtype=float)
            self.delta_xy = (float(self.end[0] - start[0]), float(self.end[1] - start[1]))
        elif isinstance(segment, Arc):
            center = np.asarray(segment.center, dtype=float)
            offset = start - center
            self.radius = float(np.hypot(*offset))
            self.angle0 = math.atan2(offset[1], offset[0])
            self.sweep = math.radians(segment.sweep_deg)
            self.smooth = segment.profile == "smooth"
            a = self.angle0 + self.sweep
            self.end = center + self.radius * np.array([math.cos(a), math.sin(a)])
            self.center_xy = (float(center[0]), float(center[1]))
        elif isinstance(segment, Waypoints):
            pts = np.asarray(segment.points, dtype=float)
            self.knots = list(segment.times)
            self.spline = [[tuple(float(c) for c in cell) for cell in _clamped_spline(segment.times, pts[:, k])] for k in range(2)]
            self.end = pts[-1]
        else:
            self.end = start

    def evaluate(self, t):
        """(x, y, x', y', x'', y'') at absolute time t within this piece."""
        s = min(max(t - self.t0, 0.0), self.duration)
        kind = self.kind
        if kind is SmoothStep:
            T = self.duration
            f, df, ddf = smooth_step(s / T)
            (x0, y0), (dx, dy) = self.start_xy, self.delta_xy
            k1, k2 = df / T, ddf / (T * T)
            return x0 + f * dx, y0 + f * dy, k1 * dx, k1 * dy, k2 * dx, k2 * dy
        if kind is Arc:
            T = self.duration
            if self.smooth:
                f, df, ddf = smooth_step(s / T)
                ang, w, al = self.angle0 + self.sweep * f, self.sweep * df / T, self.sweep * ddf / (T * T)
            else:
                ang, w, al = self.angle0 + self.sweep * s / T, self.sweep / T, 0.0
            c, sn = math.cos(ang), math.sin(ang)
            r = self.radius
            cx, cy = self.center_xy
            # p = c + r e, p' = r w e', p'' = r al e' - r w^2 e, with e' = (-sin, cos)
            rw, ra, rww = r * w, r * al, r * w * w
            return cx + r * c, cy + r * sn, -rw * sn, rw * c, -ra * sn - rww * c, ra * c - rww * sn
        if kind is Waypoints:
            i = min(max(bisect.bisect_right(self.knots, s) - 1, 0), len(self.knots) - 2)
            x = s - self.knots[i]
            out = []
            for k in range(2):
                c0, c1, c2, c3 = self.spline[k][i]
                out.append((c0 + x * (c1 + x * (c2 + x * c3)), c1 + x * (2 * c2 + 3 * c3 * x), 2 * c2 + 6 * c3 * x))
            (px, vx, ax), (py, vy, ay) = out
            return px, py, vx, vy, ax, ay
        x0, y0 = self.start_xy
        return x0, y0, 0.0, 0.0, 0.0, 0.0


class Trajectory(SampledPath):
    """mu_d(t), mu_d'(t), mu_d''(t) of a TrajectoryConfig; holds the last point after the end."""

    dimension = 2  # task axes [x, y]: DesiredTrajectory's mu_desired has 3 x 2 entries

    def __init__(self, config: TrajectoryConfig):
        self.pieces = []
        point, t = np.asarray(config.start_W, dtype=float), 0.0
        for segment in config.segments:
            piece = _Piece(segment, point, t)
            self.pieces.append(piece)
            point, t = piece.end, t + piece.duration
        self.start = np.asarray(config.start_W, dtype=float)
        self.end_time = t
        self.starts = [p.t0 for p in self.pieces]

    def floats(self, t: float):
        """(x_d, y_d, x_d', y_d', x_d'', y_d'') at time t (s), as plain floats."""
        if not self.pieces:
            return float(self.start[0]), float(self.start[1]), 0.0, 0.0, 0.0, 0.0
        if t >= self.end_time:
            x, y = self.pieces[-1].evaluate(self.end_time)[:2]
            return x, y, 0.0, 0.0, 0.0, 0.0
        i = max(bisect.bisect_right(self.starts, t) - 1, 0)
        return self.pieces[i].evaluate(t)



def paper_formula(t: float):
    """The paper's eqs. (42)-(43) exactly as printed (rounded coefficients, degrees),
    with 7.4074e-5 for the last y coefficient (PAPER.md); for comparison only."""
    d = math.radians
    if t < 30:
        return 2.5, 0.5 + 0.0067 * t**2 - 1.4815e-4 * t**3
    if t < 60:
        return 2.5 + 0.8 * math.cos(d(90 + 3 * (t - 30))), 2.5 + 0.8 * math.sin(d(90 + 3 * (t - 30))) - 0.8
    if t < 90:
        return 1.7 + 0.8 * math.cos(d(-3 * (t - 60))) - 0.8, 1.7 + 0.8 * math.sin(d(-3 * (t - 60)))
    if t < 120:
        s = t - 90
        return 0.9 - 0.0080 * s**2 + 1.778e-4 * s**3, 0.9 + 0.0070 * s**2 - 1.555e-4 * s**3
    if t < 150:
        s = t - 120
        return -1.5, 3.0 - 0.0117 * s**2 + 2.592e-4 * s**3
    s = t - 150
    return -1.5 + 0.0133 * s**2 - 2.96e-4 * s**3, -0.5 + 0.0033 * s**2 - 7.4074e-5 * s**3
