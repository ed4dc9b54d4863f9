"""Trajectories: the paper's pieces, and user segments with consistent derivatives."""

import math

import numpy as np
import pytest

from auvms_drake.control.trajectory import Arc, Hold, Knot, SmoothStep, Trajectory, TrajectoryConfig, Waypoints, paper_formula


def _check_derivatives(traj, times, h=1e-5):
    for t in times:
        p0, v0, _ = traj(t - h)
        p1, v1, a1 = traj(t)
        p2, v2, _ = traj(t + h)
        np.testing.assert_allclose((p2 - p0) / (2 * h), v1, atol=1e-7)
        np.testing.assert_allclose((v2 - v0) / (2 * h), a1, atol=1e-6)


def test_paper_trajectory_corners_and_closure():
    traj = Trajectory(TrajectoryConfig())
    corners = {0: (2.5, 0.5), 30: (2.5, 2.5), 60: (1.7, 1.7), 90: (0.9, 0.9), 120: (-1.5, 3.0), 150: (-1.5, -0.5), 180: (2.5, 0.5)}
    for t, point in corners.items():
        np.testing.assert_allclose(traj(t)[0], point, atol=1e-12)
    assert traj.end_time == 180.0


def test_paper_trajectory_is_the_printed_one_with_exact_coefficients():
    traj = Trajectory(TrajectoryConfig())
    times = np.linspace(0, 179.99, 3000)
    ours = traj.sample(times)[0]
    printed = np.array([paper_formula(t) for t in times])
    # Arcs identical; cubics differ only by the paper's rounding (3 cm at most, PAPER.md).
    arcs = (times >= 30) & (times < 90)
    np.testing.assert_allclose(ours[arcs], printed[arcs], atol=1e-12)
    assert np.max(np.abs(ours - printed)) < 0.032


def test_paper_arcs_have_radius_and_speed_of_the_paper():
    traj = Trajectory(TrajectoryConfig())
    for t in np.linspace(31, 59, 9):
        p, v, a = traj(t)
        assert np.hypot(*(p - [2.5, 1.7])) == pytest.approx(0.8)
        assert np.hypot(*v) == pytest.approx(0.8 * math.radians(3.0))
        assert np.hypot(*a) == pytest.approx(0.8 * math.radians(3.0) ** 2)


def test_derivatives_are_consistent_everywhere():
    traj = Trajectory(TrajectoryConfig())
    _check_derivatives(traj, [5, 20, 44, 71, 101, 133, 166])
    user = Trajectory(TrajectoryConfig(start_W=[0, 0], segments=[
        Hold(2.0), SmoothStep([1.0, 0.5], 4.0), Arc([1.0, 0.0], -120.0, 5.0, "smooth"),
        Waypoints([Knot(0.0, [0, 0]), Knot(2.0, [0.5, 0.4]), Knot(3.0, [0.2, 1.0]), Knot(6.0, [0.0, 0.0])]),
    ]))
    _check_derivatives(user, [1.0, 3.3, 7.7, 9.1, 12.2, 13.5, 15.9, 16.5])


def test_waypoints_pass_through_points_and_start_and_end_at_rest():
    pts = [[0, 0], [1, 2], [3, 1], [3, 3]]
    knots = [Knot(t, p) for t, p in zip([0, 1, 2.5, 4], pts)]
    traj = Trajectory(TrajectoryConfig(start_W=[0, 0], segments=[Waypoints(knots)]))
    for t, p in zip([0, 1, 2.5, 4], pts):
        np.testing.assert_allclose(traj(t)[0], p, atol=1e-12)
    np.testing.assert_allclose(traj(0)[1], 0, atol=1e-12)
    np.testing.assert_allclose(traj(4 - 1e-12)[1], 0, atol=1e-9)
    # C2 at interior knots
    for knot in (1.0, 2.5):
        np.testing.assert_allclose(traj(knot - 1e-9)[2], traj(knot + 1e-9)[2], atol=1e-6)


def test_smooth_arc_starts_and_stops_at_rest_and_holds_after_end():
    traj = Trajectory(TrajectoryConfig(start_W=[1, 0], segments=[Arc([0, 0], 90.0, 2.0, "smooth")]))
    np.testing.assert_allclose(traj(0)[1], 0, atol=1e-12)
    np.testing.assert_allclose(traj(2.0 - 1e-9)[1], 0, atol=1e-8)
    np.testing.assert_allclose(traj(5.0)[0], [0, 1], atol=1e-12)


def test_trajectory_segments_load_from_scenario_yaml():
    from auvms_drake.scenario_io import load_scenario

    scenario = load_scenario("custom_trajectory")
    traj = Trajectory(scenario.controller.trajectory)
    assert traj.end_time == 60.0
    np.testing.assert_allclose(traj(5.0)[0], [2.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(traj(20.0)[0], [2.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(traj(40.0)[0], [2.0, 2.0], atol=1e-12)  # half turn about (2, 1.5)
    np.testing.assert_allclose(traj(48.0)[0], [2.4, 2.2], atol=1e-12)
    _check_derivatives(traj, [3.0, 12.0, 30.0, 44.0, 55.0])
