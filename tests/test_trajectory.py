"""Trajectories in the plane: the paper's path (paper.yaml) against the paper's printed
equations, its continuity, user paths with consistent derivatives, and the spline segment."""

import math

import numpy as np
import pytest

from auvms_drake.control.trajectory import Knot, PathSegment, Trajectory, TrajectoryConfig
from auvms_drake.scenario import load_scenario


def paper_formula(t: float):
    """The paper's eqs. (42)-(43) exactly as printed (rounded coefficients, degrees), with
    7.4074e-5 for the last y coefficient (PAPER.md): the paper's own statement of its path,
    independent of control/trajectory.py and paper.yaml."""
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


def paper_path():
    return Trajectory(load_scenario("paper").controller.trajectory)


def _check_derivatives(traj, times, h=1e-5):
    for t in times:
        p0, v0, _ = traj(t - h)
        p1, v1, a1 = traj(t)
        p2, v2, _ = traj(t + h)
        np.testing.assert_allclose((p2 - p0) / (2 * h), v1, atol=1e-7)
        np.testing.assert_allclose((v2 - v0) / (2 * h), a1, atol=1e-6)


# ---------------------------------------------------------------- the paper's path
def test_paper_trajectory_corners_and_closure():
    traj = paper_path()
    corners = {0: (2.5, 0.5), 30: (2.5, 2.5), 60: (1.7, 1.7), 90: (0.9, 0.9), 120: (-1.5, 3.0), 150: (-1.5, -0.5), 180: (2.5, 0.5)}
    for t, point in corners.items():
        np.testing.assert_allclose(traj(t)[0], point, atol=1e-12)
    assert traj.end_time == 180.0
    assert traj.dimension == 2


def test_paper_trajectory_is_the_printed_one_with_exact_coefficients():
    traj = paper_path()
    times = np.linspace(0, 179.99, 3000)
    ours = traj.sample(times)[0]
    printed = np.array([paper_formula(t) for t in times])
    # Arcs identical; cubics differ only by the paper's rounding (3 cm at most, PAPER.md).
    arcs = (times >= 30) & (times < 90)
    np.testing.assert_allclose(ours[arcs], printed[arcs], atol=1e-12)
    assert np.max(np.abs(ours - printed)) < 0.032


def test_paper_arcs_have_radius_and_speed_of_the_paper():
    traj = paper_path()
    for t in np.linspace(31, 59, 9):
        p, v, a = traj(t)
        assert np.hypot(*(p - [2.5, 1.7])) == pytest.approx(0.8)
        assert np.hypot(*v) == pytest.approx(0.8 * math.radians(3.0))
        assert np.hypot(*a) == pytest.approx(0.8 * math.radians(3.0) ** 2)


def test_paper_path_is_continuous_at_its_joints():
    """Position continuous at every joint; the velocity where the paper's pieces make it so
    (the two quarter arcs meet tangentially at 60 s) and a jump of the arc speed where a
    step at rest meets an arc at 3 deg/s (30 s, 90 s); no jump in the path's first 'hold'
    of its start or after its end."""
    traj = paper_path()
    eps = 1e-9
    speed = 0.8 * math.radians(3.0)
    assert traj.joints == [30.0, 60.0, 90.0, 120.0, 150.0]
    for t in traj.joints + [0.0, traj.end_time]:
        before, after = traj(t - eps), traj(t + eps)
        np.testing.assert_allclose(after[0], before[0], atol=1e-9, err_msg=f"t = {t}")
    for t in (60.0, 120.0, 150.0, 0.0, 180.0):
        np.testing.assert_allclose(traj(t + eps)[1], traj(t - eps)[1], atol=1e-9, err_msg=f"t = {t}")
    for t in (30.0, 90.0):
        jump = traj(t + eps)[1] - traj(t - eps)[1]
        assert np.hypot(*jump) == pytest.approx(speed, rel=1e-6), t


def test_cubic_law_is_the_smooth_step_and_its_acceleration_jumps():
    # The paper's smooth step 3 tau^2 - 2 tau^3 written here, for two cubic steps in W.
    start, a, b = np.array([2.5, 0.5]), np.array([2.5, 2.5]), np.array([-1.5, 3.0])
    traj = Trajectory(TrajectoryConfig(start_W=start.tolist(), offsets=False, segments=[
        PathSegment("step", 30.0, to=a.tolist(), time_law="cubic"),
        PathSegment("step", 20.0, to=b.tolist(), time_law="cubic")]))

    def reference(t):
        for p0, p1, t0, T in ((start, a, 0.0, 30.0), (a, b, 30.0, 20.0)):
            if t < t0 + T:
                tau = (min(max(t, t0), t0 + T) - t0) / T
                d = p1 - p0
                return p0 + (3 * tau**2 - 2 * tau**3) * d, (6 * tau - 6 * tau**2) / T * d, (6 - 12 * tau) / T**2 * d
        return b, np.zeros(2), np.zeros(2)

    for t in np.linspace(0, 55, 111):
        for ours, ref in zip(traj(t), reference(t)):
            np.testing.assert_allclose(ours, ref, atol=1e-12, err_msg=f"t = {t}")
    # ... whose acceleration jumps by 6 d / T^2 at the start (documented: use quintic for C2).
    jump = traj(1e-9)[2] - traj(-1e-9)[2]
    np.testing.assert_allclose(jump, 6 * (a - start) / 30.0**2, rtol=1e-6)


# ---------------------------------------------------------------- user paths
def user_path():
    """Every kind in the plane, points in W: a hold, a cubic step, a cubic arc, a spline."""
    return Trajectory(TrajectoryConfig(start_W=[0.0, 0.0], offsets=False, segments=[
        PathSegment("hold", 2.0),
        PathSegment("step", 4.0, to=[1.0, 0.5], time_law="cubic"),
        PathSegment("arc", 5.0, center=[1.0, 0.0], angle_deg=-120.0, time_law="cubic"),
        PathSegment("spline", 6.0, knots=[Knot(2.0, [0.5, 0.4]), Knot(3.0, [0.2, 1.0]), Knot(6.0, [0.0, 0.0])]),
    ]))


def test_derivatives_are_consistent_everywhere():
    _check_derivatives(paper_path(), [5, 20, 44, 71, 101, 133, 166])
    _check_derivatives(user_path(), [1.0, 3.3, 7.7, 9.1, 12.2, 13.5, 15.9, 16.5])


def test_user_path_is_continuous_at_its_joints():
    # Every piece of user_path starts and stops at rest, so p and p' are continuous.
    traj = user_path()
    assert traj.joints == [2.0, 6.0, 11.0]
    for t in traj.joints + [traj.end_time]:
        for k in (0, 1):
            np.testing.assert_allclose(traj(t + 1e-9)[k], traj(t - 1e-9)[k], atol=1e-8, err_msg=f"t = {t}")


def test_smooth_arc_starts_and_stops_at_rest_and_holds_after_end():
    traj = Trajectory(TrajectoryConfig(start_W=[1, 0], offsets=False,
                                       segments=[PathSegment("arc", 2.0, center=[0, 0], angle_deg=90.0, time_law="cubic")]))
    np.testing.assert_allclose(traj(0)[1], 0, atol=1e-12)
    np.testing.assert_allclose(traj(2.0 - 1e-9)[1], 0, atol=1e-8)
    np.testing.assert_allclose(traj(5.0)[0], [0, 1], atol=1e-12)
    for t in np.linspace(0.0, 2.0, 21):
        assert np.hypot(*traj(t)[0]) == pytest.approx(1.0, abs=1e-12)


# ---------------------------------------------------------------- the spline segment
def clamped_spline_reference(times, values):
    """Per-interval coefficients (c0..c3 in x = t - t_i) of the clamped cubic spline, from
    its definition as one linear system in all 4n coefficients: interpolation at both ends
    of every interval, equal first and second derivatives at every interior knot, zero slope
    at both ends. (control/trajectory.py solves for the knot slopes instead.)"""
    t, y = np.asarray(times, float), np.asarray(values, float)
    n = len(t) - 1
    A, r = np.zeros((4 * n, 4 * n)), np.zeros(4 * n)
    row = 0

    def put(i, coeffs, value=0.0, other=None):
        nonlocal row
        A[row, 4 * i:4 * i + 4] = coeffs
        if other is not None:
            A[row, 4 * other[0]:4 * other[0] + 4] = other[1]
        r[row] = value
        row += 1

    for i in range(n):
        x = t[i + 1] - t[i]
        put(i, [1, 0, 0, 0], y[i])
        put(i, [1, x, x**2, x**3], y[i + 1])
        if i + 1 < n:
            put(i, [0, 1, 2 * x, 3 * x**2], other=(i + 1, [0, -1, 0, 0]))
            put(i, [0, 0, 2, 6 * x], other=(i + 1, [0, 0, -2, 0]))
    put(0, [0, 1, 0, 0])
    put(n - 1, [0, 1, 2 * (t[n] - t[n - 1]), 3 * (t[n] - t[n - 1]) ** 2])
    assert row == 4 * n
    return np.linalg.solve(A, r).reshape(n, 4)


def test_spline_passes_its_knots_at_rest_at_its_ends_and_is_c2_inside():
    # After a 1.5 s hold at (0.3, -0.2): knots 1, 2.5, 4 s into the segment (the segment
    # starts at the hold's point), then a step, so the spline's end is a joint too.
    start = np.array([0.3, -0.2])
    knots = [(1.0, [1.0, 2.0]), (2.5, [3.0, 1.0]), (4.0, [3.0, 3.0])]
    t0 = 1.5
    traj = Trajectory(TrajectoryConfig(start_W=start.tolist(), offsets=False, segments=[
        PathSegment("hold", t0),
        PathSegment("spline", 4.0, knots=[Knot(t, p) for t, p in knots]),
        PathSegment("step", 3.0, to=[0.0, 0.0]),
    ]))
    times = [0.0] + [t for t, _ in knots]
    points = np.vstack([start] + [p for _, p in knots])
    # Through each knot at its time (from the segment's start).
    for t, p in zip(times, points):
        np.testing.assert_allclose(traj(t0 + t)[0], p, atol=1e-12)
    # At rest at both ends of the segment (and so continuous with the hold and the step).
    for t in (t0, t0 + 1e-12, t0 + 4.0 - 1e-12):
        np.testing.assert_allclose(traj(t)[1], 0.0, atol=1e-9)
    # The independent clamped spline, per axis, at many times inside (at 4 s the step
    # begins: the spline's end acceleration is not zero, only its velocity).
    ref = [clamped_spline_reference(times, points[:, k]) for k in range(2)]
    for s in np.append(np.linspace(0.0, 4.0, 161)[:-1], 4.0 - 1e-12):
        i = min(np.searchsorted(times, s, side="right") - 1, len(times) - 2)
        x = s - times[i]
        p, v, a = traj(t0 + s)
        for k in range(2):
            c0, c1, c2, c3 = ref[k][i]
            assert p[k] == pytest.approx(c0 + c1 * x + c2 * x**2 + c3 * x**3, abs=1e-12)
            assert v[k] == pytest.approx(c1 + 2 * c2 * x + 3 * c3 * x**2, abs=1e-12)
            assert a[k] == pytest.approx(2 * c2 + 6 * c3 * x, abs=1e-11)
    # C2 inside: position, velocity and acceleration agree from both sides of each interior
    # knot (the acceleration varies in the pieces: a kink would show here), and the third
    # derivative does jump there (it is a cubic spline, not one polynomial).
    for t, _ in knots[:-1]:
        before, after = traj(t0 + t - 1e-9), traj(t0 + t + 1e-9)
        for k in range(3):
            np.testing.assert_allclose(after[k], before[k], atol=1e-7)
        jerk_before = (traj(t0 + t - 1e-6)[2] - traj(t0 + t - 2e-6)[2]) / 1e-6
        jerk_after = (traj(t0 + t + 2e-6)[2] - traj(t0 + t + 1e-6)[2]) / 1e-6
        assert np.max(np.abs(jerk_after - jerk_before)) > 0.1
    _check_derivatives(traj, [t0 + 0.4, t0 + 1.7, t0 + 3.1])


def test_spline_points_are_offsets_by_default():
    knots = [Knot(1.0, [0.5, 0.0]), Knot(2.0, [0.5, 0.5])]
    in_w = Trajectory(TrajectoryConfig(start_W=[1.0, 2.0], offsets=False,
                                       segments=[PathSegment("spline", 2.0, knots=[Knot(1.0, [1.5, 2.0]), Knot(2.0, [1.5, 2.5])])]))
    offsets = Trajectory(TrajectoryConfig(segments=[PathSegment("spline", 2.0, knots=knots)]), [1.0, 2.0])
    for t in np.linspace(0.0, 2.5, 26):
        np.testing.assert_allclose(offsets.floats(t), in_w.floats(t), atol=1e-12)


@pytest.mark.parametrize("segment, message", [
    (PathSegment("spline", 1.0), r"segments\[0\]\.knots = \[\]"),
    (PathSegment("spline", 2.0, knots=[Knot(1.0, [0, 0]), Knot(1.0, [1, 1])]), r"knots\[1\]\.time = 1\.0: knot times must increase"),
    (PathSegment("spline", 2.0, knots=[Knot(0.0, [0, 0]), Knot(2.0, [1, 1])]), r"knots\[0\]\.time = 0\.0"),
    (PathSegment("spline", 3.0, knots=[Knot(1.0, [0, 0]), Knot(2.0, [1, 1])]), r"duration = 3\.0: a spline lasts until its last knot"),
    (PathSegment("spline", 2.0, knots=[Knot(2.0, [0, 0, 1])]), r"knots\[0\]\.point = \[0, 0, 1\]: expected 2"),
])
def test_bad_splines_name_their_key(segment, message):
    with pytest.raises(ValueError, match=message):
        Trajectory(TrajectoryConfig(segments=[segment]), [0.0, 0.0], key="controller.trajectory")


# ---------------------------------------------------------------- from a scenario file
def test_trajectory_segments_load_from_scenario_yaml():
    scenario = load_scenario("custom_trajectory")
    traj = Trajectory(scenario.controller.trajectory)
    assert traj.end_time == 60.0
    np.testing.assert_allclose(traj(5.0)[0], [2.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(traj(20.0)[0], [2.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(traj(40.0)[0], [2.0, 2.0], atol=1e-12)  # half turn about (2, 1.5)
    np.testing.assert_allclose(traj(48.0)[0], [2.4, 2.2], atol=1e-12)
    np.testing.assert_allclose(traj(60.0)[0], [2.5, 1.5], atol=1e-12)
    _check_derivatives(traj, [3.0, 12.0, 30.0, 44.0, 55.0])


def test_unrolled_planar_steps_and_arcs_equal_the_general_evaluation():
    """The 2-D step and arc pieces use unrolled fast paths (the controller samples them at
    every step); the general m-axis evaluation must give the same floats, for smooth and
    linear laws and both turning directions."""
    config = TrajectoryConfig(start_W=[0.3, -0.2], segments=[
        PathSegment(kind="step", to=[1.0, 2.0], duration=4.0, time_law="quintic"),
        PathSegment(kind="arc", center=[0.5, 0.5], angle_deg=135.0, duration=3.0, time_law="cubic"),
        PathSegment(kind="arc", center=[-0.5, 0.0], normal=[0.0, 0.0, -1.0], angle_deg=60.0, duration=2.0, time_law="linear"),
        PathSegment(kind="step", to=[-1.0, 0.5], duration=2.0, time_law="cubic"),
    ])
    traj = Trajectory(config)
    assert all("evaluate" in vars(p) for p in traj.pieces)  # the fast paths are in use
    times = np.linspace(-0.5, 12.0, 2501).tolist()
    fast = np.array([traj.floats(t) for t in times])
    for piece in traj.pieces:
        del piece.evaluate  # back to the class's general method
    general = np.array([traj.floats(t) for t in times])
    np.testing.assert_array_equal(fast, general)
