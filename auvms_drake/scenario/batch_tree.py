"""The scenario's batch branches (scenario/tree.py has the whole tree): what `auvms montecarlo`
draws and where batches run."""

# No `from __future__ import annotations`: yaml_load_typed needs the field types as types.

import dataclasses as dc
import math
import typing


@dc.dataclass
class Uniform:
    """Uniform on [low, high] (low == high fixes the value)."""

    low: float = 0.0
    high: float = 1.0


@dc.dataclass
class Normal:
    """Gaussian N(mean, std^2), truncated to [low, high] by redrawing."""

    mean: float = 0.0
    std: float = 1.0
    low: float = -math.inf
    high: float = math.inf


Distribution = typing.Union[Uniform, Normal]


@dc.dataclass
class MonteCarloConfig:
    """What `auvms montecarlo` randomizes, one independent draw per run (docs/batch.md).

    Draw i of a batch with seed s comes from numpy's generator seeded [s, 7, i]; every
    controller gets the same draws, so their comparison is paired. OPEN choices:
    - uncertainty_factor: each of the controller model's parameters (the task model's
      uncertainty names) gets its own factor; U(0.7, 1.3) brackets the paper's uniform 0.8
      by model errors of either sign.
    - current_speed (m/s) and current_direction_deg (from the world x axis): the horizontal
      current; U(0, 0.4) covers the paper's 0.22 m/s; a Gauss-Markov current keeps its type
      and gets its mean drawn; the vertical component is kept.
    - disturbance_scale multiplies every disturbance's constant part.
    - randomize_seed draws a new seed per run (sensor noise, Gauss-Markov current, the
      estimator's initial value).
    - tie_restoring_to_mass: the nominal buoyancy takes the mass's drawn factor, so that a
      vehicle trimmed neutral is neutral to its controller as well (docs/results.md 8).
    """

    runs: int = 100
    uncertainty_factor: Distribution = dc.field(default_factory=lambda: Uniform(0.7, 1.3))
    current_speed: Distribution = dc.field(default_factory=lambda: Uniform(0.0, 0.4))
    current_direction_deg: Distribution = dc.field(default_factory=lambda: Uniform(0.0, 360.0))
    disturbance_scale: Distribution = dc.field(default_factory=lambda: Uniform(0.5, 1.5))
    randomize_seed: bool = True
    tie_restoring_to_mass: bool = True


@dc.dataclass
class BatchConfig:
    """Where a sweep or Monte Carlo batch runs (the command line overrides both).

    workers: local processes, 0 = one per core. scheduler: a Dask distributed scheduler
    address ("tcp://host:8786"); empty runs on the local process pool.
    """

    workers: int = 0
    scheduler: str = ""


__all__ = ["Uniform", "Normal", "Distribution", "MonteCarloConfig", "BatchConfig"]
