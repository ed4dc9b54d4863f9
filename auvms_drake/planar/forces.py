"""The planar fast path's force plumbing: thrust and disturbances as generalized forces.

The hand-expanded water block (hydrodynamics.py) takes the sum of every other force on one
generalized-force input, so on this path the forces that the general path applies as
spatial forces (Drake's Propeller for the thrusters, a wrench on a body for a disturbance)
are written as closed-form generalized forces on q = [x, y, psi, th1, th2], each a C++
SymbolicVectorSystem (tested equal to the spatial forces mapped by the plant's Jacobian,
tests/test_planar_water.py):

    thrust          [R(psi) (B f)_xy; (B f)_N; 0; 0], B the allocation matrix's X, Y, N rows
    wrench, world   on the hull at Bo: [f_x, f_y, m_z, 0, 0]; on link2 at the end effector:
                    [f_x, f_y, J' f] (the paper's end-effector disturbance)
    wrench, body    on the hull at Bo: [R(psi) [f_x, f_y]; m_z; 0; 0]
    joint torques   on th1, th2

each component constant plus amplitude sin(2 pi f t). Any other disturbance has no closed
form here and is a one-line ScenarioError (use the general path).

Blocks (symbolic, in C++):
    ThrustGeneralizedForce   input state (10), thrust (n)  -> output generalized_force (5)
    DisturbanceForce         input state (10)              -> output generalized_force (5)
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from auvms_drake.errors import ScenarioError
from auvms_drake.physics.symbolic_block import symbolic_block
from auvms_drake.planar.kinematics import RigidBodyParams


def thrust_generalized_force(psi, thrusts, B):
    """Generalized force of the thrusts: the body wrench B f rotated by the heading."""
    X = sum(B[0, i] * thrusts[i] for i in range(B.shape[1]))
    Y = sum(B[1, i] * thrusts[i] for i in range(B.shape[1]))
    N = sum(B[2, i] * thrusts[i] for i in range(B.shape[1]))
    c, s = np.cos(psi), np.sin(psi)
    return [c * X - s * Y, s * X + c * Y, N, 0.0 * N, 0.0 * N]


def ThrustGeneralizedForce(B):
    """The planar map thrust -> generalized force; B: 3 x n (rows X, Y, N)."""
    B = np.asarray(B, dtype=float)
    return symbolic_block(
        "thrust_to_generalized_force",
        [("state", 10, (2,)), ("thrust", B.shape[1])],  # the heading psi is entry 2 of the state
        "generalized_force",
        lambda psi, f: thrust_generalized_force(psi[0], f, B),
    )


def _form(entry, params: RigidBodyParams, key: str):
    """(frame, where) of a scenario disturbance entry in the fast path: where is 'hull' or 'ee'."""
    if hasattr(entry, "joints"):  # joint torques (scenario.tree.JointTorques); else a wrench
        if list(entry.joints) != ["th1", "th2"] and set(entry.joints) - {"th1", "th2"}:
            raise ScenarioError(f"scenario key '{key}.joints' = {entry.joints}: the planar fast path has th1 and th2")
        return "joints", None
    nonplanar = [i for i in (2, 3, 4) if entry.wrench[i] or entry.amplitude[i]]
    if nonplanar:
        raise ScenarioError(f"scenario key '{key}.wrench': components {nonplanar} (f_z, m_x, m_y) do not act in the plane; "
                            "the planar fast path takes f_x, f_y, m_z")
    p = [float(x) for x in entry.p_BoQ_B]
    if entry.body == "hull" and p == [0.0, 0.0, 0.0]:
        return entry.frame, "hull"
    if entry.body == "link2" and entry.frame == "world" and np.allclose(p, [params.L2, 0.0, 0.0], rtol=0, atol=1e-12) \
            and not (entry.wrench[5] or entry.amplitude[5]):
        return "world", "ee"
    raise ScenarioError(
        f"scenario key '{key}': the planar fast path has closed forms for a wrench on the hull at its origin and a world "
        f"force on link2 at the end effector [{params.L2}, 0, 0]; this one is on '{entry.body}' at {p} ({entry.frame}): "
        "use the general path"
    )


def disturbance_force(t, q, entries, params: RigidBodyParams, forms):
    """Sum of the entries' generalized forces (5) at time t and configuration q; floats or
    Expressions. forms: _form of each entry."""
    d = [0.0 * q[0]] * 5
    for entry, (frame, where) in zip(entries, forms):
        wave = np.sin(2 * math.pi * entry.frequency_hz * t)
        if frame == "joints":
            amplitude = list(entry.amplitude) or [0.0] * len(entry.joints)
            for name, c, a in zip(entry.joints, entry.constant, amplitude):
                i = 3 if name == "th1" else 4
                d[i] = d[i] + c + a * wave
            continue
        w = [c + a * wave for c, a in zip(entry.wrench, entry.amplitude)]
        fx, fy, mz = w[0], w[1], w[5]
        if where == "hull":
            if frame == "body":
                c, s = np.cos(q[2]), np.sin(q[2])
                fx, fy = c * fx - s * fy, s * fx + c * fy
            d[0], d[1], d[2] = d[0] + fx, d[1] + fy, d[2] + mz
        else:  # a world force at the end effector: J' f
            a = (q[2], q[2] + q[3], q[2] + q[3] + q[4])
            lever = params.lever_arms("ee")
            moments = [sum(l * (-np.sin(a[k]) * fx + np.cos(a[k]) * fy) for k, l in enumerate(lever) if k >= j) for j in range(3)]
            d = [d[0] + fx, d[1] + fy, d[2] + moments[0], d[3] + moments[1], d[4] + moments[2]]
    return d


def DisturbanceForce(entries, params: RigidBodyParams, keys):
    """The generalized force of the scenario's disturbance entries (module docstring): a C++
    ConstantVectorSource when it depends on neither time nor state, else a symbolic block."""
    forms = [_form(e, params, k) for e, k in zip(entries, keys)]
    varies = any(getattr(e, "frequency_hz", 0.0) and any(e.amplitude) for e in entries)
    moves = any(frame == "body" or where == "ee" for frame, where in forms)
    if not varies and not moves:
        builder = DiagramBuilder()
        value = disturbance_force(0.0, np.zeros(5), entries, params, forms)
        source = builder.AddSystem(ConstantVectorSource(np.asarray(value, dtype=float)))
        source.set_name("constant_disturbance")
        builder.ExportOutput(source.get_output_port(), "generalized_force")
        diagram = builder.Build()
        diagram.set_name("external_disturbance")
        return diagram
    return symbolic_block(
        "external_disturbance", [("state", 10)], "generalized_force",
        lambda t, state: [e + 0.0 * state[0] for e in disturbance_force(t, state[:5], entries, params, forms)],
        uses_time=True,
    )


__all__ = ["ThrustGeneralizedForce", "thrust_generalized_force", "DisturbanceForce", "disturbance_force"]
