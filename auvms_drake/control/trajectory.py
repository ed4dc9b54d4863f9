"""Desired tool-point paths mu_d(t) in W, with consistent velocity and acceleration: holds,
steps, arcs, helices and splines, in 3-D (a floating vehicle) or 2-D (a planar one).

Pure Python/NumPy, no Drake. A path is a start point and a list of `PathSegment`s, each
lasting `duration` seconds and starting where the previous one ended:

- "hold": stay put.
- "step": go to `to` along the straight line.
- "spline": pass through each knot's `point` at its `time` (s from the segment's start,
  increasing; the last one is the segment's `duration`) with a clamped cubic spline per
  axis: C2 inside, zero velocity at the segment's ends (the time law does not apply).
- "arc": turn by `angle_deg` about the axis through `center` along `normal` (right-handed:
  positive is counter-clockwise seen from the tip of `normal`). The circle is the one the
  segment's start point lies on: its centre is the foot of the start point on the axis, its
  radius the start point's distance from the axis. With `rise` != 0 the point moves `rise`
  metres along the unit normal at the same time, in step with the angle: a helix (a depth
  change while turning, for `normal` = [0, 0, 1] and `rise` < 0 in Drake's z-up world).

Every segment moves with a time law s(tau), tau = (t - t_start) / duration in [0, 1]: the
fraction of the way (steps) or of the angle and rise (arcs). `time_law`:

- "quintic" (default): s = 10 tau^3 - 15 tau^4 + 6 tau^5, zero velocity AND acceleration
  at both ends, so position, velocity and acceleration are continuous across joints;
- "cubic": the paper's smooth step 3 tau^2 - 2 tau^3: zero
  velocity at the ends, but the acceleration jumps by 6 d / T^2 there;
- "linear": constant rate, as the paper's arcs at 3 deg/s; the velocity jumps at the ends.

Points (`to`, `center`, knots) are offsets from the path's start point (`offsets: true`, the
default), so one path description fits any start, or points in W (`offsets: false`, as the
paper prints its path). The start point is `TrajectoryConfig.start_W` if given, else the
point the builder passes: the tool's initial position p_WT(0). Frames: W (Drake's world, z up),
metres. Any dimension m >= 1 for holds, steps and splines; arcs need m = 3 (or m = 2, where `normal`
must be [0, 0, +-1] and `rise` 0).

The paper's path (eqs. 42-43, PAPER.md section 5), in auvms_drake/scenarios/paper.yaml: from
(2.5, 0.5) a cubic step to (2.5, 2.5) in 30 s; a quarter arc about (2.5, 1.7) sweeping
+90 deg and one about (0.9, 1.7) sweeping -90 deg, each at 3 deg/s (the linear law); cubic
steps to (-1.5, 3.0), (-1.5, -0.5) and back to (2.5, 0.5), 30 s each. The printed
coefficients are these steps rounded (tests/test_trajectory.py compares).

The config is a dataclass tree of plain floats, lists and strings, loadable by pydrake's
yaml_load_typed (e.g. `{kind: arc, center: [0.6, 0.3, 0.0], normal: [0, 0, 1],
angle_deg: 90, duration: 10}`). The default path holds the start point.
"""


import bisect
import dataclasses as dc
import math
import typing

import numpy as np

from auvms_drake.control.path_samples import SampledPath

KINDS = ("hold", "step", "arc", "spline")
TIME_LAWS = ("quintic", "cubic", "linear")


@dc.dataclass
class Knot:
    """A spline's point at `time` (s from its segment's start)."""

    time: float = 1.0
    point: typing.List[float] = dc.field(default_factory=list)


@dc.dataclass
class PathSegment:
    """One piece of a path (module docstring). Fields a kind does not use are ignored:
    hold: duration; step: to, duration, time_law; arc: center, normal, angle_deg, rise,
    duration, time_law; spline: knots, duration (= the last knot's time)."""

    kind: str = "hold"
    duration: float = 1.0
    to: typing.List[float] = dc.field(default_factory=list)
    center: typing.List[float] = dc.field(default_factory=list)
    normal: typing.List[float] = dc.field(default_factory=lambda: [0.0, 0.0, 1.0])
    angle_deg: float = 90.0
    rise: float = 0.0
    time_law: str = "quintic"
    knots: typing.List[Knot] = dc.field(default_factory=list)


@dc.dataclass
class TrajectoryConfig:
    """A tool-point path: its start and segments (default: none, the start is held).

    start_W: the start point in W (m); empty: the point given to Trajectory (the tool's
    initial position). offsets: segment points are offsets from the start point (true) or
    points in W (false)."""

    start_W: typing.List[float] = dc.field(default_factory=list)
    offsets: bool = True
    segments: typing.List[PathSegment] = dc.field(default_factory=list)


# ---------------------------------------------------------------- time laws
def quintic(tau: float):
    """s, s', s'' of 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] (derivatives in tau)."""
    t2 = tau * tau
    return t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau)), 30.0 * t2 * (1.0 + tau * (-2.0 + tau)), 60.0 * tau * (1.0 + tau * (-3.0 + 2.0 * tau))


def cubic(tau: float):
    """s, s', s'' of 3 tau^2 - 2 tau^3 (the paper's smooth step)."""
    return 3.0 * tau * tau - 2.0 * tau**3, 6.0 * tau - 6.0 * tau * tau, 6.0 - 12.0 * tau


def linear(tau: float):
    return tau, 1.0, 0.0


_LAWS = {"quintic": quintic, "cubic": cubic, "linear": linear}


# ---------------------------------------------------------------- checks
def check_trajectory(config: TrajectoryConfig, dimension: int, key: str = "trajectory"):
    """Raises ValueError naming the first key (under `key`) whose value cannot make a path
    of `dimension` axes starting at a point of that size."""
    if config.start_W and len(config.start_W) != dimension:
        raise ValueError(f"{key}.start_W = {config.start_W}: expected {dimension} values")
    for i, seg in enumerate(config.segments):
        k = f"{key}.segments[{i}]"
        if seg.kind not in KINDS:
            raise ValueError(f"{k}.kind = {seg.kind!r}: use one of {', '.join(KINDS)}")
        if not (math.isfinite(seg.duration) and seg.duration > 0.0):
            raise ValueError(f"{k}.duration = {seg.duration}: must be a finite number > 0")
        if seg.kind not in ("hold", "spline") and seg.time_law not in TIME_LAWS:
            raise ValueError(f"{k}.time_law = {seg.time_law!r}: use one of {', '.join(TIME_LAWS)}")
        if seg.kind == "step":
            if len(seg.to) != dimension or not all(math.isfinite(x) for x in seg.to):
                raise ValueError(f"{k}.to = {seg.to}: expected {dimension} finite values")
        elif seg.kind == "spline":
            if not seg.knots:
                raise ValueError(f"{k}.knots = []: a spline needs at least one knot")
            last = 0.0
            for j, knot in enumerate(seg.knots):
                if len(knot.point) != dimension or not all(math.isfinite(x) for x in knot.point):
                    raise ValueError(f"{k}.knots[{j}].point = {knot.point}: expected {dimension} finite values")
                if not (math.isfinite(knot.time) and knot.time > last):
                    raise ValueError(f"{k}.knots[{j}].time = {knot.time}: knot times must increase from 0 (after {last:g})")
                last = knot.time
            if abs(last - seg.duration) > 1e-9 * max(1.0, last):
                raise ValueError(f"{k}.duration = {seg.duration}: a spline lasts until its last knot ({last:g} s)")
        elif seg.kind == "arc":
            if dimension not in (2, 3):
                raise ValueError(f"{k}.kind = 'arc': arcs need a 2-D or 3-D path, this one has {dimension} axes")
            if len(seg.center) != dimension or not all(math.isfinite(x) for x in seg.center):
                raise ValueError(f"{k}.center = {seg.center}: expected {dimension} finite values")
            if len(seg.normal) != 3 or not all(math.isfinite(x) for x in seg.normal) or math.hypot(*seg.normal) == 0.0:
                raise ValueError(f"{k}.normal = {seg.normal}: expected 3 finite values, not all zero")
            if dimension == 2 and (seg.normal[0] != 0.0 or seg.normal[1] != 0.0 or seg.rise != 0.0):
                raise ValueError(f"{k}: a 2-D arc turns in the plane: normal [0, 0, +-1] and rise 0 (got {seg.normal}, {seg.rise})")
            if not (math.isfinite(seg.angle_deg) and math.isfinite(seg.rise)):
                raise ValueError(f"{k}: angle_deg = {seg.angle_deg}, rise = {seg.rise}: must be finite")


# ---------------------------------------------------------------- evaluation
def clamped_spline(times, values):
    """Per-interval cubic coefficients (c0, c1, c2, c3) of the clamped C2 spline through
    values at times (zero slope at both ends)."""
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
    """One segment bound to its start point and start time; evaluates in plain floats
    (the controller calls it at every sample)."""

    def __init__(self, seg: PathSegment, start, origin, t0: float, key: str):
        self.t0 = t0
        self.T = float(seg.duration)
        self.kind = seg.kind
        self.law = _LAWS.get(seg.time_law, quintic)
        start = np.asarray(start, dtype=float)
        m = len(start)
        self.m = m
        self.start = tuple(float(x) for x in start)
        if seg.kind == "step":
            end = np.asarray(origin, dtype=float) + np.asarray(seg.to, dtype=float)
            self.delta = tuple(float(x) for x in end - start)
            self.end = end
        elif seg.kind == "arc":
            n = np.asarray(seg.normal, dtype=float)
            n = n / np.linalg.norm(n)
            centre = np.asarray(origin, dtype=float) + np.asarray(seg.center, dtype=float)
            if m == 2:
                offset = start - centre
                self.radius = float(np.hypot(*offset))
                if self.radius < 1e-9:
                    raise ValueError(f"{key}.center = {seg.center}: the arc starts at its centre (radius 0)")
                u = offset / self.radius
                w = np.array([-u[1], u[0]]) * math.copysign(1.0, n[2])
                axis_point, n_m = centre, np.zeros(2)
            else:
                # The circle through the start point about the axis (centre, n).
                axis_point = centre + float((start - centre) @ n) * n
                offset = start - axis_point
                self.radius = float(np.linalg.norm(offset))
                if self.radius < 1e-9:
                    raise ValueError(f"{key}.center = {seg.center}: the arc starts on its axis (radius 0)")
                u = offset / self.radius
                w = np.cross(n, u)
                n_m = n
            self.sweep = math.radians(seg.angle_deg)
            self.rise = float(seg.rise)
            self.axis_point = tuple(float(x) for x in axis_point)
            self.u, self.w, self.n = (tuple(float(x) for x in v) for v in (u, w, n_m))
            a = self.sweep
            self.end = axis_point + self.radius * (math.cos(a) * u + math.sin(a) * w) + self.rise * n_m
        elif seg.kind == "spline":
            points = np.vstack([start] + [np.asarray(origin, dtype=float) + np.asarray(k.point, dtype=float) for k in seg.knots])
            self.knot_times = [0.0] + [float(k.time) for k in seg.knots]
            self.spline = [[tuple(float(c) for c in cell) for cell in clamped_spline(self.knot_times, points[:, i])]
                           for i in range(m)]
            self.end = points[-1]
        else:
            self.end = start
        # The paper's path is 2-D steps and arcs, evaluated at every control sample: those
        # two get unrolled versions (same operations in the same order, so bit-identical).
        if m == 2 and seg.kind == "step":
            self.evaluate = self._step2
        elif m == 2 and seg.kind == "arc":
            self.evaluate = self._arc2

    def _step2(self, t: float):
        T = self.T
        s = min(max(t - self.t0, 0.0), T)
        f, df, ddf = self.law(s / T)
        k1, k2 = df / T, ddf / (T * T)
        (x0, y0), (dx, dy) = self.start, self.delta
        return [x0 + f * dx, y0 + f * dy, k1 * dx, k1 * dy, k2 * dx, k2 * dy]

    def _arc2(self, t: float):
        T = self.T
        s = min(max(t - self.t0, 0.0), T)
        f, df, ddf = self.law(s / T)
        sweep = self.sweep
        ang, w, al = sweep * f, sweep * df / T, sweep * ddf / (T * T)
        c, sn = math.cos(ang), math.sin(ang)
        r = self.radius
        rc, rs = r * c, r * sn
        vt = r * w
        at, ar = r * al, r * w * w
        (u0, u1), (v0, v1), (a0, a1) = self.u, self.w, self.axis_point
        # A 2-D arc has rise 0 and no normal component; "+ 0.0" keeps the general
        # formula's floating-point sums (h N = 0.0) so both paths agree bit for bit.
        t0, t1 = c * v0 - sn * u0, c * v1 - sn * u1
        return [a0 + rc * u0 + rs * v0 + 0.0, a1 + rc * u1 + rs * v1 + 0.0,
                vt * t0 + 0.0, vt * t1 + 0.0,
                at * t0 - ar * (c * u0 + sn * v0) + 0.0, at * t1 - ar * (c * u1 + sn * v1) + 0.0]

    def evaluate(self, t: float):
        """[p (m), p' (m), p'' (m)] at absolute time t within this piece, plain floats."""
        T = self.T
        s = min(max(t - self.t0, 0.0), T)
        m = self.m
        if self.kind == "step":
            f, df, ddf = self.law(s / T)
            k1, k2 = df / T, ddf / (T * T)
            d = self.delta
            return [x + f * dx for x, dx in zip(self.start, d)] + [k1 * dx for dx in d] + [k2 * dx for dx in d]
        if self.kind == "arc":
            f, df, ddf = self.law(s / T)
            sweep, rise = self.sweep, self.rise
            ang, w, al = sweep * f, sweep * df / T, sweep * ddf / (T * T)
            h, dh, ddh = rise * f, rise * df / T, rise * ddf / (T * T)
            c, sn = math.cos(ang), math.sin(ang)
            r = self.radius
            # p = a + r e_r + h n, p' = r w e_t + h' n, p'' = r al e_t - r w^2 e_r + h'' n,
            # with e_r = c u + s v, e_t = -s u + c v
            rc, rs = r * c, r * sn
            vt = r * w
            at, ar = r * al, r * w * w
            U, V, N, A = self.u, self.w, self.n, self.axis_point
            pos = [A[i] + rc * U[i] + rs * V[i] + h * N[i] for i in range(m)]
            vel = [vt * (c * V[i] - sn * U[i]) + dh * N[i] for i in range(m)]
            acc = [at * (c * V[i] - sn * U[i]) - ar * (c * U[i] + sn * V[i]) + ddh * N[i] for i in range(m)]
            return pos + vel + acc
        if self.kind == "spline":
            times = self.knot_times
            i = min(max(bisect.bisect_right(times, s) - 1, 0), len(times) - 2)
            x = s - times[i]
            pos, vel, acc = [], [], []
            for cells in self.spline:
                c0, c1, c2, c3 = cells[i]
                pos.append(c0 + x * (c1 + x * (c2 + x * c3)))
                vel.append(c1 + x * (2 * c2 + 3 * c3 * x))
                acc.append(2 * c2 + 6 * c3 * x)
            return pos + vel + acc
        return list(self.start) + [0.0] * (2 * m)


class Trajectory(SampledPath):
    """mu_d(t), mu_d'(t), mu_d''(t) of a TrajectoryConfig; holds the last point after the
    end (and the start point before 0). `dimension` axes; `floats(t)` gives the 3m floats
    [p, p', p''] that DesiredTrajectory outputs.

    initial_point_W: the start point when config.start_W is empty (the tool's initial
    position). Raises ValueError naming the bad key (under `key`)."""

    def __init__(self, config: TrajectoryConfig, initial_point_W=None, key: str = "trajectory"):
        start = config.start_W if config.start_W else initial_point_W
        if start is None or len(start) == 0:
            raise ValueError(f"{key}.start_W is empty and no initial point was given")
        start = np.asarray(start, dtype=float)
        if start.ndim != 1 or not np.all(np.isfinite(start)):
            raise ValueError(f"{key}: start point {start.tolist()}: expected finite values")
        self.dimension = len(start)
        check_trajectory(config, self.dimension, key)
        self.start = start
        self.pieces = []
        origin = start if config.offsets else np.zeros(len(start))
        point, t = start, 0.0
        for i, seg in enumerate(config.segments):
            piece = _Piece(seg, point, origin, t, f"{key}.segments[{i}]")
            self.pieces.append(piece)
            point, t = piece.end, t + piece.T
        self.end_point = np.asarray(point, dtype=float)
        self.end_time = t
        self.starts = [p.t0 for p in self.pieces]
        m = self.dimension
        self._rest_start = [float(x) for x in start] + [0.0] * (2 * m)
        self._rest_end = [float(x) for x in self.end_point] + [0.0] * (2 * m)

    @property
    def joints(self):
        """The times (s) where one segment ends and the next begins."""
        return self.starts[1:]

    def floats(self, t: float):
        """[p (m), p' (m), p'' (m)] at time t (s), as plain floats."""
        if not self.pieces or t < 0.0:
            return list(self._rest_start)
        if t >= self.end_time:
            return list(self._rest_end)
        return self.pieces[bisect.bisect_right(self.starts, t) - 1].evaluate(t)



__all__ = [
    "Knot", "PathSegment", "TrajectoryConfig", "Trajectory", "check_trajectory", "clamped_spline", "quintic",
    "cubic", "linear", "KINDS", "TIME_LAWS",
]
