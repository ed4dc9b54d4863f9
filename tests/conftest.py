"""Shared helpers: scenarios with chosen effects, and one-shot simulations."""

import pathlib
import sys

# The benchmark helpers (scripts/profiling.py: CallCounter) live beside the benchmarks, outside the package.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))

import numpy as np
import pytest

from auvms_drake.scenario_io import apply_overrides, load_scenario
from auvms_drake.simulate import advance, build_simulation, timeseries

# Every effect off: the bare rigid multibody plant, at rest, in still water.
QUIET = [
    "current=!ConstantCurrent {velocity_W: [0.0, 0.0]}",
    "drag.enabled=false",
    "added_mass.enabled=false",
    "joint_friction.enabled=false",
    "disturbance.enabled=false",
    "sensors.noise_enabled=false",
    "sensors.dynamics_enabled=false",
    "thrusters.time_constant=0.0",
    "joint_motors.time_constant=0.0",
]


def make_scenario(*overrides, quiet=True):
    return apply_overrides(load_scenario("paper"), (QUIET if quiet else []) + list(overrides))


def run(scenario, duration=None):
    sim = build_simulation(scenario)
    advance(sim, duration if duration is not None else scenario.duration)
    return sim, timeseries(sim)


def plant_acceleration(sim):
    """v' of the plant at the simulator's current context (after Initialize)."""
    plant = sim.handles.plant
    plant_context = plant.GetMyContextFromRoot(sim.simulator.get_context())
    return plant.EvalTimeDerivatives(plant_context).CopyToVector()[5:]


@pytest.fixture
def rng():
    return np.random.default_rng(20170101)
