"""The paper's planar AUVMS through the general water systems (issue 10, item 6).

`water.implementation` general (Drag + AddedMass of auvms_drake.water, the coefficients as
HydroBody parameters) and fused (WaterFused) must reproduce the hand-expanded planar block
(planar_fast): every logged channel of a 20 s open-loop run with every effect on, in the
constant and in a Gauss-Markov current, to 1e-9 (measured: <= 5.3e-15); with added mass on the
links, where the planar block runs its general planar laws (added_mass.py); and the closed
loop's tracking metrics.
"""

import functools

import numpy as np
import pytest

from auvms_drake.planar.general_water import planar_hydro_bodies
from auvms_drake.runner import simulate_run
from auvms_drake.scenario import AddedMassConfig, HydrodynamicDragConfig
from profiling import CallCounter
from auvms_drake.scenario_io import ScenarioError, apply_overrides, load_scenario, validate
from auvms_drake.simulate import advance, build_simulation, timeseries

# Open loop with a body wrench and joint torques that turn the hull and swing the arm, so
# every term (sway-yaw couplings, Munk moment, link drag) is exercised.
COMMANDS = ["open_loop.body_wrench_B=[30.0, -20.0, 5.0]", "open_loop.joint_torques=[1.0, -0.5]"]
TOLERANCE = 1e-9


@functools.lru_cache(maxsize=None)
def series(scenario_name, implementation, duration, extra=()):
    scenario = apply_overrides(
        load_scenario(scenario_name),
        COMMANDS + [f"duration={duration}", f"water.implementation={implementation}", *extra],
    )
    sim = build_simulation(scenario)
    advance(sim, duration)
    return sim, timeseries(sim)


def assert_every_channel_equal(a, b, tol=TOLERANCE):
    assert a.keys() == b.keys()
    worst = {name: float(np.max(np.abs(a[name] - b[name]))) for name in a}
    assert max(worst.values()) < tol, worst


@pytest.mark.parametrize("implementation", ["general", "fused"])
@pytest.mark.parametrize("scenario_name", ["paper", "gauss_markov"])
def test_open_loop_series_equals_the_planar_fast_path_over_20_s(scenario_name, implementation):
    _, fast = series(scenario_name, "planar_fast", 20.0)
    _, general = series(scenario_name, implementation, 20.0)
    assert np.ptp(fast["q"][:, 2]) > 0.5  # the hull turns
    if scenario_name == "gauss_markov":
        assert np.ptp(fast["current"][:, 0]) > 0.01  # the current varies
    assert_every_channel_equal(general, fast)


def test_links_with_added_mass_equal_the_planar_general_laws():
    extra = ("added_mass.link1=[0.6, 0.9, 0.01]", "added_mass.link2=[0.3, 0.5, 0.004]")
    _, planar = series("paper", "planar_fast", 10.0, extra)
    _, general = series("paper", "general", 10.0, extra)
    _, without = series("paper", "general", 10.0)
    assert np.max(np.abs(without["q"][-1] - general["q"][-1])) > 1e-3  # the links' added mass matters
    assert_every_channel_equal(general, planar)


@pytest.mark.parametrize("extra", [("added_mass.enabled=false",), ("drag.enabled=false",)])
def test_drag_alone_and_added_mass_alone_equal_the_planar_block(extra):
    _, planar = series("paper", "planar_fast", 5.0, extra)
    _, general = series("paper", "general", 5.0, extra)
    assert_every_channel_equal(general, planar)


def test_the_general_path_runs_the_general_systems():
    sim, _ = series("paper", "general", 20.0)
    names = {s.get_name() for s in sim.diagram.GetSystems()}
    assert "hydrodynamics" not in names
    assert {"water_drag", "water_added_mass"} <= names
    # Each Python water system is really called (counted from outside, over a short run).
    scenario = apply_overrides(load_scenario("paper"), COMMANDS + ["duration=0.5", "water.implementation=general"])
    sim = build_simulation(scenario)
    with CallCounter(sim.handles.python_systems) as counter:
        advance(sim, 0.5)
    assert all(calls > 0 for calls in counter.counts.values()), counter.counts
    sim, _ = series("paper", "fused", 20.0)
    assert "water_fused" in {s.get_name() for s in sim.diagram.GetSystems()}


def test_closed_loop_tracking_metrics_equal_the_fast_paths():
    """Table 2's metrics (the proposed controller, 10 s): equal far beyond 4 digits."""
    metrics = {}
    for implementation in ("planar_fast", "general"):
        scenario = apply_overrides(load_scenario("paper"), ["duration=10.0", f"water.implementation={implementation}"])
        metrics[implementation] = simulate_run(scenario, "proposed")[2]["tracking_after_5s"]
    for axis in "xy":
        for key, value in metrics["planar_fast"][axis].items():
            assert metrics["general"][axis][key] == pytest.approx(value, rel=1e-9), (axis, key)


def test_coefficients_map_to_the_stated_hydro_bodies():
    """The HydroBody entries, Fossen order [u, v, w, p, q, r], are Appendix A's."""
    from auvms_drake.planar.kinematics import RigidBodyParams

    drag, added = HydrodynamicDragConfig(), AddedMassConfig(link1=[0.6, 0.9, 0.01])
    hull, link1, link2 = (b.validated() for b in planar_hydro_bodies(drag, added, RigidBodyParams()))
    assert hull.linear_damping[1, 5] == drag.Yr and hull.linear_damping[5, 1] == drag.Nv
    assert hull.quadratic_damping[5, 1, 5] == drag.Yrr and hull.quadratic_damping[1, 5, 1] == drag.Nvv
    np.testing.assert_array_equal(np.diag(hull.added_mass), [30.0, 80.0, 0.0, 0.0, 0.0, 30.0])
    np.testing.assert_array_equal(np.diag(link1.linear_damping), [0.5, 1.5, 0.0, 0.0, 0.0, 0.5])
    np.testing.assert_array_equal(np.diag(link1.added_mass), [0.6, 0.9, 0.0, 0.0, 0.0, 0.01])
    assert link1.p_BoBr_B.tolist() == [0.15, 0.0, 0.0] and link2.p_BoBr_B.tolist() == [0.1, 0.0, 0.0]


def test_bad_implementation_and_non_dissipative_coefficients_are_named():
    with pytest.raises(ScenarioError, match="'water.implementation' = 'genral'"):
        validate(apply_overrides(load_scenario("paper"), ["water.implementation=genral"]))
    scenario = apply_overrides(load_scenario("paper"), ["water.implementation=general", "drag.Yr=400.0"])
    with pytest.raises(ScenarioError, match="drag.*hull.*linear_damping must dissipate"):
        build_simulation(scenario)
