"""The paper's planar AUVMS through the general water systems (issue 10, item 6).

`water.implementation` separate (Drag + AddedMass of auvms_drake.water, the scenario's
water.bodies as HydroBody parameters) and fused (WaterFused) must reproduce the
hand-expanded planar fast path (planar_fast: planar/hydrodynamics.py, with the thrust and
the disturbances as its closed-form generalized forces, planar/forces.py): every logged
channel of the WHOLE 180 s paper run with the proposed controller, to 1e-9 (measured:
<= 7.1e-12); every channel of a 20 s open-loop run with every effect on, in the constant
and in a Gauss-Markov current (measured: <= 5.3e-15); with added mass on the links, where
the fast path runs its general planar laws (added_mass.py); drag alone and added mass
alone. The fast path's disturbance forces equal the general path's spatial forces mapped
by the plant at any state, and a model or coefficient the fast path does not write out is
refused in one line.
"""

import copy
import functools
import math

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import MultibodyForces
from pydrake.systems.framework import DiagramBuilder

from auvms_drake.errors import ScenarioError
from auvms_drake.physics.disturbance import BodyWrench, WorldWrench
from auvms_drake.planar.forces import DisturbanceForce
from auvms_drake.planar.parameters import fast_path_parameters
from auvms_drake.scenario import apply_overrides, load_scenario, validate
from auvms_drake.scenario.tree import JointTorques, Wrench
from auvms_drake.simulation import build_simulation
from auvms_drake.simulation.metrics import tracking_metrics
from auvms_drake.simulation.plant_model import add_model, scenario_plant
from auvms_drake.simulation.water_bodies import hydro_bodies
from conftest import advance_within, run
from profiling import CallCounter

# Open loop with a body wrench and joint torques that turn the hull and swing the arm, so
# every term (sway-yaw couplings, Munk moment, link drag) is exercised.
COMMANDS = ["open_loop.wrench_B=[30.0, -20.0, 0.0, 0.0, 0.0, 5.0]", "open_loop.joint_torques=[1.0, -0.5]"]
TOLERANCE = 1e-9
GENERAL = ("separate", "fused")
LINK_ADDED_MASS = (("link1", (0.6, 0.9, 0.01)), ("link2", (0.3, 0.5, 0.004)))  # [a11, a22, a66]
# The closed loop: the paper's run with the proposed law. The fused controller (the same
# functions as the blocks in one LeafSystem, bit-identical outputs) keeps the three 180 s
# runs near 50 s; the controller is the same in every run compared.
CLOSED_LOOP = ["controller.implementation=fused"]
CLOSED_LOOP_BUDGET_S = 150.0


def _scenario(scenario_name, implementation, duration, link_added_mass=(), without=None, overrides=COMMANDS):
    """A shipped scenario with the water implementation; link_added_mass: ((link, [a11, a22,
    a66]), ...) put on its links' water bodies; without "added_mass" or "drag": those
    coefficients zeroed on every body."""
    scenario = apply_overrides(load_scenario(scenario_name),
                               list(overrides) + [f"duration={duration}", f"water.implementation={implementation}"])
    bodies = copy.deepcopy(scenario.water.bodies)
    added = dict(link_added_mass)
    for body in bodies:
        if body.body in added:
            a11, a22, a66 = added[body.body]
            body.added_mass = [a11, a22, 0.0, 0.0, 0.0, a66]
        if without == "added_mass":
            body.added_mass = [0.0] * 6
        elif without == "drag":
            body.linear_damping, body.quadratic_damping = [0.0] * 6, [0.0] * 6
    scenario.water.bodies = bodies
    validate(scenario)
    return scenario


@functools.lru_cache(maxsize=None)
def series(scenario_name, implementation, duration, link_added_mass=(), without=None):
    return run(_scenario(scenario_name, implementation, duration, link_added_mass, without))


@functools.lru_cache(maxsize=None)
def closed_loop(implementation):
    """(sim, series) of the whole paper run (180 s) with the proposed controller."""
    scenario = _scenario("paper", implementation, load_scenario("paper").duration, overrides=CLOSED_LOOP)
    assert scenario.duration == 180.0
    return run(scenario, controller="proposed", budget_s=CLOSED_LOOP_BUDGET_S)


def assert_every_channel_equal(a, b, tol=TOLERANCE):
    """Every numeric channel of two series within tol; every name channel identical."""
    assert a.keys() == b.keys()
    worst = {}
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        assert x.shape == y.shape, name
        if x.dtype.kind in "fiub":
            worst[name] = float(np.max(np.abs(x - y))) if x.size else 0.0
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)
    assert max(worst.values()) < tol, worst


def _names(sim):
    return {s.get_name() for s in sim.diagram.GetSystems()}


@pytest.mark.parametrize("implementation", GENERAL)
def test_the_whole_paper_run_with_the_controller_equals_the_planar_fast_path(implementation):
    fast_sim, fast = closed_loop("planar_fast")
    general_sim, general = closed_loop(implementation)
    assert "hydrodynamics" in _names(fast_sim) and "hydrodynamics" not in _names(general_sim)
    assert "controller_proposed_fused" in _names(general_sim)
    assert fast["t"][-1] == pytest.approx(180.0)
    assert np.ptp(fast["ee"][:, 0]) > 3.0 and np.ptp(fast["ee"][:, 1]) > 3.0  # the tool went round the path
    assert np.max(np.abs(fast["thrust"])) > 20.0 and np.ptp(fast["tau_dis_hat"][:, 1]) > 0.5  # thrusters and estimator at work
    assert_every_channel_equal(general, fast)
    # Table 2's metrics follow (whole run and from t = 5 s): equal far beyond 4 digits.
    for after in (0.0, 5.0):
        expected, got = tracking_metrics(fast, after), tracking_metrics(general, after)
        for axis in "xy":
            for key, value in expected[axis].items():
                assert got[axis][key] == pytest.approx(value, rel=1e-9), (after, axis, key)


@pytest.mark.parametrize("implementation", GENERAL)
@pytest.mark.parametrize("scenario_name", ["paper", "gauss_markov"])
def test_open_loop_series_equals_the_planar_fast_path_over_20_s(scenario_name, implementation):
    _, fast = series(scenario_name, "planar_fast", 20.0)
    _, general = series(scenario_name, implementation, 20.0)
    assert np.ptp(fast["q"][:, 2]) > 0.5  # the hull turns
    if scenario_name == "gauss_markov":
        assert np.ptp(fast["current"][:, 0]) > 0.01  # the current varies
    assert_every_channel_equal(general, fast)


def test_links_with_added_mass_equal_the_planar_general_laws():
    _, planar = series("paper", "planar_fast", 10.0, LINK_ADDED_MASS)
    _, general = series("paper", "separate", 10.0, LINK_ADDED_MASS)
    _, without = series("paper", "separate", 10.0)
    assert np.max(np.abs(without["q"][-1] - general["q"][-1])) > 1e-3  # the links' added mass matters
    assert_every_channel_equal(general, planar)


@pytest.mark.parametrize("without", ["added_mass", "drag"])
def test_drag_alone_and_added_mass_alone_equal_the_planar_block(without):
    _, planar = series("paper", "planar_fast", 5.0, without=without)
    _, general = series("paper", "separate", 5.0, without=without)
    _, both = series("paper", "separate", 5.0)
    assert np.max(np.abs(both["q"][-1] - general["q"][-1])) > 1e-3  # the zeroed coefficients mattered
    assert_every_channel_equal(general, planar)


def test_the_general_path_runs_the_general_systems():
    sim, _ = series("paper", "separate", 20.0)
    names = _names(sim)
    assert "hydrodynamics" not in names and "thrust_to_generalized_force" not in names
    assert {"water_drag", "water_added_mass"} <= names
    # Each Python water system is really called (counted from outside, over a short run).
    sim = build_simulation(_scenario("paper", "separate", 0.5))
    with CallCounter(sim.station.python_systems) as counter:
        advance_within(sim, 0.5)
    assert {"water_drag", "water_added_mass"} <= set(counter.counts)
    assert all(calls > 0 for calls in counter.counts.values()), counter.counts
    sim, _ = series("paper", "fused", 20.0)
    assert "water_fused" in _names(sim)
    sim, _ = series("paper", "planar_fast", 20.0)
    assert {"hydrodynamics", "thrust_to_generalized_force", "external_disturbance"} <= _names(sim)
    assert not {"water_drag", "water_added_mass", "water_fused"} & _names(sim)


def test_coefficients_map_to_the_stated_hydro_bodies():
    """The paper scenario's water.bodies as HydroBody entries, Fossen order [u, v, w, p, q, r],
    are Appendix A's; the fast path reads them back into Appendix A's names."""
    scenario = _scenario("paper", "planar_fast", 1.0, LINK_ADDED_MASS[:1])
    built = scenario_plant(scenario)
    bodies = {b.body: b for b in hydro_bodies(built.plant, scenario.water)}
    hull, link1, link2 = bodies["hull"], bodies["link1"], bodies["link2"]
    assert hull.linear_damping[1, 5] == 40.0 and hull.linear_damping[5, 1] == 30.0  # Yr, Nv
    # D_n[j, i, j]: the coefficient of |nu_j| nu_j in force i: Yrr |r| r in sway, Nvv |v| v in yaw.
    assert hull.quadratic_damping[5, 1, 5] == 80.0 and hull.quadratic_damping[1, 5, 1] == 60.0
    np.testing.assert_array_equal(np.diag(hull.linear_damping), [70.0, 100.0, 0.0, 0.0, 0.0, 50.0])
    np.testing.assert_array_equal([hull.quadratic_damping[j, j, j] for j in range(6)], [100.0, 200.0, 0.0, 0.0, 0.0, 100.0])
    np.testing.assert_array_equal(np.diag(hull.added_mass), [30.0, 80.0, 0.0, 0.0, 0.0, 30.0])
    np.testing.assert_array_equal(np.diag(link1.linear_damping), [0.5, 1.5, 0.0, 0.0, 0.0, 0.5])
    np.testing.assert_array_equal(np.diag(link1.added_mass), [0.6, 0.9, 0.0, 0.0, 0.0, 0.01])
    assert link1.p_BoBr_B.tolist() == [0.15, 0.0, 0.0] and link2.p_BoBr_B.tolist() == [0.1, 0.0, 0.0]
    fast = fast_path_parameters(built.plant, built.layout.base, built.bodies, scenario.joints.friction,
                                built.layout.motor_joints, "water.implementation")
    d = fast.drag
    assert (d.Xu, d.Xuu, d.Yv, d.Yvv, d.Yr, d.Yrr, d.Nv, d.Nvv, d.Nr, d.Nrr) == (70, 100, 100, 200, 40, 80, 30, 60, 50, 100)
    assert (d.link1, d.link2) == ([0.5, 1.5, 0.5], [0.3, 0.9, 0.3])
    assert (fast.added_mass.hull, fast.added_mass.link1, fast.added_mass.link2) == ([30, 80, 30], [0.6, 0.9, 0.01], [0, 0, 0])
    f = fast.friction
    assert (f.enabled, f.coulomb, f.viscous, f.smoothing_velocity) == (True, [0.2, 0.1], [0.3, 0.2], 0.05)


def _general_generalized_force(plant, plant_context, spatial_forces):
    forces = MultibodyForces(plant)
    for applied in spatial_forces:
        body = plant.get_body(applied.body_index)
        p_BoBq_W = body.EvalPoseInWorld(plant_context).rotation() @ applied.p_BoBq_B
        body.AddInForce(plant_context, p_BoBq_W, applied.F_Bq_W, plant.world_frame(), forces)
    return plant.CalcGeneralizedForces(plant_context, forces)


def test_fast_path_disturbances_equal_the_general_spatial_forces_at_any_state(rng):
    """Each closed form of planar/forces.py (a wrench on the hull at Bo, world- or
    body-fixed; a world force on link2 at the end effector; joint torques), constant plus a
    sine, against what the general path applies: the spatial force of physics/disturbance.py
    mapped by the plant (J' F), the joint torques on the joints' velocities."""
    entries = [
        Wrench(body="hull", frame="world", wrench=[10.0, 5.0, 0.0, 0.0, 0.0, 0.5], amplitude=[2.0, 1.0, 0.0, 0.0, 0.0, 0.3],
               frequency_hz=0.2),
        Wrench(body="hull", frame="body", wrench=[3.0, -4.0, 0.0, 0.0, 0.0, 0.2], amplitude=[1.0, 0.0, 0.0, 0.0, 0.0, 0.1],
               frequency_hz=0.5),
        Wrench(body="link2", frame="world", p_BoQ_B=[0.2, 0.0, 0.0], wrench=[1.5, -2.0, 0.0, 0.0, 0.0, 0.0],
               amplitude=[0.5, 0.5, 0.0, 0.0, 0.0, 0.0], frequency_hz=0.3),
        JointTorques(joints=["th1", "th2"], constant=[0.2, 0.1], amplitude=[0.05, 0.02], frequency_hz=0.4),
    ]
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    add_model(plant, load_scenario("paper").model)
    plant.Finalize()
    body_wrench = builder.AddSystem(BodyWrench(plant, "hull"))
    builder.Connect(plant.get_body_poses_output_port(), body_wrench.GetInputPort("body_poses"))
    builder.ExportInput(body_wrench.GetInputPort("wrench_B"), "wrench_B")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    params = fast_path_parameters(*_paper_fit()).params
    blocks = [DisturbanceForce([e], params, [f"disturbances[{i}]"]) for i, e in enumerate(entries)]
    blocks.append(DisturbanceForce(entries, params, [f"disturbances[{i}]" for i in range(len(entries))]))
    block_contexts = [b.CreateDefaultContext() for b in blocks]
    th = [plant.GetJointByName(j).velocity_start() for j in ("th1", "th2")]
    for _ in range(8):
        t = rng.uniform(0.0, 10.0)
        x = rng.uniform(-2, 2, 10)
        plant.SetPositionsAndVelocities(plant_context, x)
        expected = []
        for e in entries:
            wave = math.sin(2 * math.pi * e.frequency_hz * t)
            if isinstance(e, JointTorques):
                tau = np.zeros(5)
                tau[th] = np.array(e.constant) + np.array(e.amplitude) * wave
                expected.append(tau)
                continue
            w = np.array(e.wrench) + np.array(e.amplitude) * wave
            if e.frame == "world":
                applier = WorldWrench(plant, e.body, e.p_BoQ_B)
                applier_context = applier.CreateDefaultContext()
                applier.GetInputPort("wrench_W").FixValue(applier_context, w)
                spatial = applier.GetOutputPort("spatial_forces").Eval(applier_context)
            else:
                diagram.GetInputPort("wrench_B").FixValue(context, w)
                spatial = body_wrench.GetOutputPort("spatial_forces").Eval(body_wrench.GetMyContextFromRoot(context))
            expected.append(_general_generalized_force(plant, plant_context, spatial))
        expected.append(sum(expected))
        for block, block_context, tau in zip(blocks, block_contexts, expected):
            block_context.SetTime(t)
            if block.num_input_ports():
                block.GetInputPort("state").FixValue(block_context, x)
            np.testing.assert_allclose(block.GetOutputPort("generalized_force").Eval(block_context), tau, atol=1e-12)
            assert np.max(np.abs(tau)) > 0.01  # the comparison is not of zeros


def _paper_fit():
    """fast_path_parameters' arguments for the paper scenario, as the station passes them."""
    scenario = load_scenario("paper")
    built = scenario_plant(scenario)
    layout = built.layout
    return built.plant, layout.base, built.bodies, scenario.joints.friction, layout.motor_joints, "water.implementation"


def test_bad_implementation_and_non_dissipative_coefficients_are_named():
    with pytest.raises(ScenarioError, match="'water.implementation' = 'genral'"):
        validate(apply_overrides(load_scenario("paper"), ["water.implementation=genral"]))
    # Yr = 400 next to Yv = 100, Nr = 50: the linear damping's symmetric part is indefinite.
    for implementation in ("separate", "fused", "planar_fast"):
        scenario = _scenario("paper", implementation, 1.0)
        scenario.water.bodies[0].linear_damping[1 * 6 + 5] = 400.0
        with pytest.raises(ScenarioError, match=r"water\.bodies\[0\].*hull.*linear_damping must dissipate"):
            build_simulation(scenario)


def test_the_fast_path_refuses_what_it_does_not_write_out():
    bluerov2 = apply_overrides(load_scenario("bluerov2_heavy_alpha"), ["water.implementation=planar_fast"])
    with pytest.raises(ScenarioError, match="'water.implementation'.*paper's AUVMS only.*floating base; use the general path"):
        build_simulation(bluerov2)
    coupled = _scenario("paper", "planar_fast", 1.0)
    coupled.water.bodies[0].linear_damping[0 * 6 + 1] = coupled.water.bodies[0].linear_damping[1 * 6 + 0] = 5.0  # X_v, Y_u
    with pytest.raises(ScenarioError, match="'water.implementation'.*hull's linear_damping.*use the general path"):
        build_simulation(coupled)
    push_on_link1 = "disturbances=[!Wrench {body: link1, wrench: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]}]"
    on_link1 = _scenario("paper", "planar_fast", 1.0, overrides=COMMANDS + [push_on_link1])
    with pytest.raises(ScenarioError, match=r"'disturbances\[0\]'.*use the general path"):
        build_simulation(on_link1)
    build_simulation(apply_overrides(on_link1, ["water.implementation=separate"]))  # the general path takes them all
