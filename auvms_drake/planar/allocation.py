"""Thrust allocation for the planar hull (no Drake here).

A thruster i at [x_i, y_i]_B whose thrust f_i acts along angle alpha_i gives the body wrench

    [X, Y, N]_B = B f,   column i of B = [cos alpha_i, sin alpha_i, x_i sin alpha_i - y_i cos alpha_i]

Allocation takes the minimum-norm solution f = pinv(B) tau. If some |f_i| exceeds the limit
the whole vector is scaled by limit / max |f_i|, so the wrench keeps its direction and only
its size shrinks; the scale (1 = no saturation) is reported.
"""

from __future__ import annotations

import math

import numpy as np


def allocation_matrix(units) -> np.ndarray:
    """B (3 x n) from thrusters with `position_B` and `direction_deg`."""
    cols = []
    for unit in units:
        x, y = unit.position_B
        a = math.radians(unit.direction_deg)
        cols.append([math.cos(a), math.sin(a), x * math.sin(a) - y * math.cos(a)])
    return np.array(cols).T


def allocate(B_pinv, wrench_B, max_thrust: float):
    """(thrusts, scale) for a desired body wrench; scale < 1 when saturation shrank it.

    B_pinv is the n x 3 pseudo-inverse (array or nested sequence); plain float math, since
    this runs at every control step.
    """
    X, Y, N = (float(w) for w in wrench_B)
    f = [r[0] * X + r[1] * Y + r[2] * N for r in (B_pinv.tolist() if hasattr(B_pinv, "tolist") else B_pinv)]
    peak = max(abs(x) for x in f) if f else 0.0
    if peak > max_thrust:
        scale = max_thrust / peak
        # the clip only removes rounding: after scaling, max |f_i| = max_thrust
        return np.array([min(max(x * scale, -max_thrust), max_thrust) for x in f]), scale
    return np.array(f), 1.0
