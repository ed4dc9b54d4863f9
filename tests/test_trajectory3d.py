"""The 3-D (any-dimension) paths of control/trajectory.py: continuity at the joints,
derivatives, geometry of arcs and helices, the BlueROV2 study's path (its scenario file), and
bad input. (The planar paths, the paper's among them, and the spline: test_trajectory.py.)"""

import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from auvms_drake.control.trajectory import Knot, PathSegment, Trajectory, TrajectoryConfig
from auvms_drake.scenario import load_scenario

P0 = [0.3, -0.2, -1.1]
TILTED = [1.0, -2.0, 0.5]  # an arc plane that is neither horizontal nor vertical


def tour():
    """Every kind of segment, arcs in three different planes, a helix."""
    return TrajectoryConfig(segments=[
        PathSegment("hold", 1.5),
        PathSegment("step", 6.0, to=[0.4, 0.1, -0.2]),
        PathSegment("arc", 8.0, center=[0.4, 0.4, -0.2], normal=[0, 0, 1], angle_deg=120.0),
        PathSegment("arc", 7.0, center=[0.0, 0.2, 0.3], normal=TILTED, angle_deg=-75.0),
        PathSegment("arc", 9.0, center=[0.2, 0.0, 0.0], normal=[0, 1, 0], angle_deg=200.0, rise=0.25),
        PathSegment("step", 5.0, to=[0.0, 0.0, 0.0]),
    ])


def numerical_derivative(f, t, dt=1e-5):
    return (np.asarray(f(t + dt)) - np.asarray(f(t - dt))) / (2 * dt)


def test_position_velocity_and_acceleration_are_continuous_at_the_joints():
    path = Trajectory(tour(), P0)
    eps = 1e-7
    assert len(path.joints) == 5
    for t in path.joints + [path.end_time]:
        before, after = np.array(path.floats(t - eps)), np.array(path.floats(t + eps))
        # Peak speed, acceleration and jerk are O(1): a jump shows as >> 1e-5.
        np.testing.assert_allclose(after, before, atol=1e-5, err_msg=f"t = {t}")
        # The quintic law starts and stops at rest with zero acceleration.
        np.testing.assert_allclose(after[3:], 0.0, atol=1e-5)


@pytest.mark.parametrize("law", ["quintic", "cubic", "linear"])
def test_velocity_and_acceleration_are_the_derivatives_of_position(law):
    cfg = tour()
    for seg in cfg.segments:
        seg.time_law = law
    path = Trajectory(cfg, P0)
    m = path.dimension
    rng = np.random.default_rng(1)
    joints = np.array([0.0] + path.joints + [path.end_time])
    times = rng.uniform(0.0, path.end_time, 300)
    times = times[np.min(np.abs(times[:, None] - joints[None, :]), axis=1) > 1e-3]  # not across a joint
    for t in times:
        d = np.array(path.floats(t))
        v_num = numerical_derivative(lambda s: path.floats(s)[:m], t)
        a_num = numerical_derivative(lambda s: path.floats(s)[m:2 * m], t)
        np.testing.assert_allclose(d[m:2 * m], v_num, atol=1e-8, err_msg=f"t = {t}")
        np.testing.assert_allclose(d[2 * m:], a_num, atol=1e-8, err_msg=f"t = {t}")


def _arc_window(path, index):
    t0 = path.starts[index]
    return t0, t0 + path.pieces[index].T


@pytest.mark.parametrize("index, center, normal, angle, rise", [
    (2, [0.4, 0.4, -0.2], [0, 0, 1], 120.0, 0.0),
    (3, [0.0, 0.2, 0.3], TILTED, -75.0, 0.0),
    (4, [0.2, 0.0, 0.0], [0, 1, 0], 200.0, 0.25),
])
def test_arcs_stay_on_their_circle_and_turn_by_their_angle(index, center, normal, angle, rise):
    path = Trajectory(tour(), P0)
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    c = np.asarray(P0) + center  # offsets from the start point
    t0, t1 = _arc_window(path, index)
    p_start = np.array(path.floats(t0)[:3])
    # The circle: centre = the start point's foot on the axis, radius = its distance from it.
    foot = c + ((p_start - c) @ n) * n
    radius = np.linalg.norm(p_start - foot)
    assert radius > 0.05
    times = np.linspace(t0, t1, 201)
    points = np.array([path.floats(t)[:3] for t in times])
    height = (points - foot) @ n  # along the axis
    radial = points - foot - height[:, None] * n
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), radius, atol=1e-12)
    # Flat arc: in the plane; helix: the rise follows the angle (both with the same law).
    u0 = radial[0] / radius
    angles = np.unwrap(np.arctan2(radial @ np.cross(n, u0), radial @ u0))
    np.testing.assert_allclose(angles[-1], math.radians(angle), atol=1e-12)
    np.testing.assert_allclose(height, rise * angles / math.radians(angle), atol=1e-12)


def test_holds_stay_and_the_path_holds_its_end_point():
    path = Trajectory(tour(), P0)
    for t in (0.0, 0.7, 1.49):
        assert path.floats(t) == list(P0) + [0.0] * 6
    end = path.floats(path.end_time + 5.0)
    np.testing.assert_allclose(end[:3], P0, atol=1e-12)  # the tour returns to the start
    assert end[3:] == [0.0] * 6
    assert path.floats(-1.0) == list(P0) + [0.0] * 6


def test_any_dimension_for_steps_holds_and_splines():
    knots = [Knot(1.0, [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]), Knot(2.0, [0.0, 1.0, -1.0, 0.0, 2.0, 0.0])]
    cfg = TrajectoryConfig(segments=[PathSegment("step", 4.0, to=[1.0, 0.0, -1.0, 2.0, 0.5, 0.1]),
                                     PathSegment("hold", 1.0), PathSegment("spline", 2.0, knots=knots)])
    path = Trajectory(cfg, np.zeros(6))
    assert path.dimension == 6
    # The spline (after 5 s) passes its knots (offsets from the start, 0) at rest at its end.
    np.testing.assert_allclose(path(6.0)[0], knots[0].point, atol=1e-12)
    np.testing.assert_allclose(path(7.0)[0], knots[1].point, atol=1e-12)
    np.testing.assert_allclose(path(7.0 - 1e-12)[1], 0.0, atol=1e-9)
    p, v, a = path(2.0)
    tau = 0.5
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / 4.0
    dds = (60 * tau - 180 * tau**2 + 120 * tau**3) / 16.0
    to = np.array(cfg.segments[0].to)
    np.testing.assert_allclose(p, s * to, atol=1e-15)
    np.testing.assert_allclose(v, ds * to, atol=1e-15)
    np.testing.assert_allclose(a, dds * to, atol=1e-15)


def bluerov2_path_config():
    return load_scenario("bluerov2_heavy_alpha").controller.trajectory


def test_bluerov2_scenario_path():
    # Given relative to the initial tool point: the same shape from any start.
    cfg = bluerov2_path_config()
    assert cfg.offsets and not cfg.start_W
    a = Trajectory(cfg, [0.0, 0.0, 0.0])
    b = Trajectory(cfg, P0)
    assert a.dimension == 3 and 55.0 <= a.end_time <= 65.0
    times = np.arange(0.0, a.end_time + 1.0, 0.01)
    pa, va, aa = a.sample(times)
    pb, vb, ab = b.sample(times)
    np.testing.assert_allclose(pb - P0, pa, atol=1e-12)
    np.testing.assert_allclose(vb, va, atol=1e-12)
    # Uses x, y and a depth change; starts and ends at the initial point.
    assert np.all(np.ptp(pa, axis=0) >= [0.5, 0.5, 0.2]) and pa[:, 2].min() < -0.2
    np.testing.assert_allclose(pa[-1], 0.0, atol=1e-12)
    # Speeds and accelerations a BlueROV2 + arm can follow.
    assert np.linalg.norm(va, axis=1).max() <= 0.2
    assert np.linalg.norm(aa, axis=1).max() <= 0.05
    # It has steps and arcs (a helix among them), and continuous acceleration.
    kinds = [s.kind for s in cfg.segments]
    assert "step" in kinds and "arc" in kinds and any(s.rise != 0 for s in cfg.segments)
    assert np.abs(np.diff(aa, axis=0)).max() < 1e-3


def test_config_round_trips_through_drake_yaml():
    cfg = tour()
    cfg.start_W = [1.0, 2.0, 3.0]
    cfg.segments.append(PathSegment("spline", 3.0, knots=[Knot(1.0, [0.1, 0.2, 0.3]), Knot(3.0, [0.0, 0.0, 0.0])]))
    text = yaml_dump_typed(cfg)
    back = yaml_load_typed(schema=TrajectoryConfig, data=text)
    assert back == cfg
    loaded = yaml_load_typed(schema=TrajectoryConfig, data="""
segments:
  - {kind: step, to: [0.5, 0, 0], duration: 5}
  - {kind: arc, center: [0.5, 0.3, 0], normal: [0, 0, 1], angle_deg: 90, rise: -0.1, duration: 5}
""")
    path = Trajectory(loaded, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(path.floats(10.0)[:3], [0.8, 0.3, -0.1], atol=1e-12)


@pytest.mark.parametrize("segment, start, message", [
    (PathSegment("spiral", 1.0), P0, r"segments\[0\]\.kind = 'spiral'"),
    (PathSegment("step", 0.0, to=[0, 0, 0]), P0, r"segments\[0\]\.duration = 0\.0"),
    (PathSegment("step", 1.0, to=[0, 0]), P0, r"segments\[0\]\.to = \[0, 0\]: expected 3"),
    (PathSegment("step", 1.0, to=[0, 0, 0], time_law="sine"), P0, r"time_law = 'sine'"),
    (PathSegment("arc", 1.0, center=[0, 0, 0], normal=[0, 0, 1]), P0, r"center = \[0, 0, 0\]: the arc starts on its axis"),
    (PathSegment("arc", 1.0, center=[1, 0, 0], normal=[0, 0, 0]), P0, r"normal = \[0, 0, 0\]"),
    (PathSegment("arc", 1.0, center=[1, 0, 0, 0]), [0, 0, 0, 0], r"arcs need a 2-D or 3-D path"),
])
def test_bad_segments_name_their_key(segment, start, message):
    with pytest.raises(ValueError, match=message):
        Trajectory(TrajectoryConfig(segments=[segment]), start, key="controller.trajectory")
    with pytest.raises(ValueError, match=r"start_W is empty"):
        Trajectory(TrajectoryConfig())
