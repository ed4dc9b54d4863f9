"""External generalized disturbance d of eq. (1).

    d(t) = constant + amplitude sin(2 pi f t)        on [x, y, psi, th1, th2]

frame "world": the x, y components act along W's axes (the generalized coordinates' own
directions). frame "body": they act along the hull's axes and are rotated by psi into W.

Block `ExternalDisturbance` (C++: ConstantVectorSource, or a SymbolicVectorSystem when it
varies in time or is body-fixed):
    input  state (10)              plant [q; v] (only when frame is "body")
    output generalized_force (5)   N, N, N m, N m, N m
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from auvms_drake.scenario import DisturbanceConfig
from auvms_drake.symbolic_block import symbolic_block


def disturbance_force(t, psi, cfg: DisturbanceConfig):
    """d(t) for one time and heading; floats or Expressions."""
    wave = np.sin(2 * math.pi * cfg.frequency_hz * t)
    d = [c + a * wave for c, a in zip(cfg.constant, cfg.amplitude)]
    if cfg.frame == "body":
        c, s = np.cos(psi), np.sin(psi)
        d[0], d[1] = c * d[0] - s * d[1], s * d[0] + c * d[1]
    return d


def is_constant_world(cfg: DisturbanceConfig) -> bool:
    return cfg.frame == "world" and (cfg.frequency_hz == 0 or not any(cfg.amplitude))


def ExternalDisturbance(cfg: DisturbanceConfig):
    """The disturbance block; see the module docstring for its ports."""
    if is_constant_world(cfg):
        builder = DiagramBuilder()
        src = builder.AddSystem(ConstantVectorSource(np.asarray(disturbance_force(0.0, 0.0, cfg), dtype=float)))
        src.set_name("constant_disturbance")
        builder.ExportOutput(src.get_output_port(), "generalized_force")
        diagram = builder.Build()
        diagram.set_name("external_disturbance")
        return diagram
    return symbolic_block(
        "external_disturbance",
        [("state", 10)],
        "generalized_force",
        lambda t, state: [e + 0.0 * state[0] for e in disturbance_force(t, state[2], cfg)],
        uses_time=True,
    )
