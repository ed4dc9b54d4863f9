"""External generalized disturbance d of eq. (1).

    d(t) = constant + amplitude sin(2 pi f t)        on [x, y, psi, th1, th2]

frame "world": the x, y components act along W's axes (the generalized coordinates' own
directions). frame "body": they act along the hull's axes and are rotated by psi into W.
frame "end_effector": the x, y components are a force on the end effector along W's axes,
entering as J(q)' [d_x, d_y] (a task-space disturbance, used to test the estimator).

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

from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.scenario import DisturbanceConfig
from auvms_drake.physics.symbolic_block import symbolic_block


def disturbance_force(t, q, cfg: DisturbanceConfig, params: RigidBodyParams = RigidBodyParams()):
    """d(t) for one time and configuration q; floats or Expressions."""
    wave = np.sin(2 * math.pi * cfg.frequency_hz * t)
    d = [c + a * wave for c, a in zip(cfg.constant, cfg.amplitude)]
    if cfg.frame == "body":
        c, s = np.cos(q[2]), np.sin(q[2])
        d[0], d[1] = c * d[0] - s * d[1], s * d[0] + c * d[1]
    elif cfg.frame == "end_effector":
        fx, fy = d[0], d[1]
        a = (q[2], q[2] + q[3], q[2] + q[3] + q[4])
        lever = params.lever_arms("ee")
        # J' f: columns of the end-effector Jacobian for psi, th1, th2
        moments = [
            sum(l * (-np.sin(a[k]) * fx + np.cos(a[k]) * fy) for k, l in enumerate(lever) if k >= j)
            for j in range(3)
        ]
        d = [fx, fy, d[2] + moments[0], d[3] + moments[1], d[4] + moments[2]]
    return d


def is_constant_world(cfg: DisturbanceConfig) -> bool:
    return cfg.frame == "world" and (cfg.frequency_hz == 0 or not any(cfg.amplitude))


def ExternalDisturbance(cfg: DisturbanceConfig, params: RigidBodyParams = RigidBodyParams()):
    """The disturbance block; see the module docstring for its ports."""
    if is_constant_world(cfg):
        builder = DiagramBuilder()
        src = builder.AddSystem(ConstantVectorSource(np.asarray(disturbance_force(0.0, np.zeros(5), cfg), dtype=float)))
        src.set_name("constant_disturbance")
        builder.ExportOutput(src.get_output_port(), "generalized_force")
        diagram = builder.Build()
        diagram.set_name("external_disturbance")
        return diagram
    return symbolic_block(
        "external_disturbance",
        [("state", 10)],
        "generalized_force",
        lambda t, state: [e + 0.0 * state[0] for e in disturbance_force(t, state[:5], cfg, params)],
        uses_time=True,
    )
