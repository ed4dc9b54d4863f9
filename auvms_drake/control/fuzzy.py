"""The PID-like fuzzy inference of the paper (section 3.1, Table 1), exact and fast.

Conventions (no Drake here):
- inputs E, dE and the output live on the universe [-1, 1]; inputs are clipped to it;
- seven triangular sets NL NM NS Z PS PM PL with peaks p_k = -1 + k/3 (k = 0..6), each
  reaching 0 at its neighbours' peaks, so neighbours cross at membership 0.5; the outer
  sets reach 1 at the ends of the universe (their outer halves lie outside it);
- rule (i, j) -> output set clip(i + j, -3, 3) in signed indices NL = -3 .. PL = +3
  (Table 1); min for AND, clipping implication, max aggregation;
- centre of area of the aggregated set over [-1, 1], computed exactly: on each interval
  between two peaks the aggregate is max(min(a, 1 - tau), min(b, tau)), whose area and
  first moment have closed forms (`_cell_moments`).

`infer(E, dE)` takes scalars or numpy arrays. Its output range is [-8/9, 8/9] (the
centroid of a half triangle at the universe's end).
"""

from __future__ import annotations


import numpy as np

N_SETS = 7
PEAKS = tuple(-1.0 + k / 3.0 for k in range(N_SETS))
# Table 1 as output index (0 = NL .. 6 = PL) for input indices i (e) and j (e').
RULES = tuple(tuple(min(max(i + j - 3, 0), 6) for j in range(N_SETS)) for i in range(N_SETS))


def memberships(x: float) -> list[float]:
    """Membership of x in each of the seven sets (x is clipped to [-1, 1])."""
    x = min(max(x, -1.0), 1.0)
    out = [0.0] * N_SETS
    cell = min(int((x + 1.0) * 3.0), 5)
    t = (x + 1.0) * 3.0 - cell
    out[cell] = 1.0 - t
    out[cell + 1] += t
    return out


def _cell_moments(a: float, b: float):
    """(int f, int tau f) over tau in [0, 1] for f = max(min(a, 1 - tau), min(b, tau)).

    f follows the falling clipped set g1 = min(a, 1 - tau) up to where it meets the rising
    one g2 = min(b, tau), then g2. They meet at tau = a (g1 still flat, g2 still rising),
    at tau = 1 - b (g1 falling, g2 flat) or at tau = 1/2 (both sloped); the three cases
    cover every a, b in [0, 1].
    """
    if a <= 0.5 and a <= b:
        x = a
    elif b <= 0.5 and b <= a:
        x = 1.0 - b
    else:
        x = 0.5
    c = 1.0 - a  # g1 = a on [0, c], 1 - tau after
    xx = x * x
    if x <= c:
        area, moment = a * x, 0.5 * a * xx
    else:
        cc = c * c
        area = a * c + (x - c) - 0.5 * (xx - cc)
        moment = 0.5 * a * cc + 0.5 * (xx - cc) - (xx * x - cc * c) / 3.0
    if x >= b:  # g2 = b on [x, 1]
        area += b * (1.0 - x)
        moment += 0.5 * b * (1.0 - xx)
    else:
        bb = b * b
        area += 0.5 * (bb - xx) + b * (1.0 - b)
        moment += (bb * b - xx * x) / 3.0 + 0.5 * b * (1.0 - bb)
    return area, moment


def infer_scalar(e: float, de: float) -> float:
    """Crisp output for one pair of normalized inputs.

    Straight-line float code (it runs twice per control sample): at most four rules fire,
    those of the two sets each input touches, and their output sets span [lo, hi].
    """
    e, de = float(e), float(de)
    e = -1.0 if e < -1.0 else (1.0 if e > 1.0 else e)
    de = -1.0 if de < -1.0 else (1.0 if de > 1.0 else de)
    x = (e + 1.0) * 3.0
    i = int(x) if x < 5.0 else 5
    t = x - i
    y = (de + 1.0) * 3.0
    j = int(y) if y < 5.0 else 5
    u = y - j
    strength = [0.0] * N_SETS
    lo, hi = N_SETS, -1
    for a, ma in ((i, 1.0 - t), (i + 1, t)):
        if ma <= 0.0:
            continue
        row = RULES[a]
        for b, mb in ((j, 1.0 - u), (j + 1, u)):
            s = ma if ma < mb else mb
            if s > 0.0:
                k = row[b]
                if s > strength[k]:
                    strength[k] = s
                if k < lo:
                    lo = k
                if k > hi:
                    hi = k
    area = moment = 0.0
    for cell in range(lo - 1 if lo > 0 else 0, (hi if hi < 5 else 5) + 1):
        A, B = _cell_moments(strength[cell], strength[cell + 1])
        # y = p_cell + tau / 3 and dy = dtau / 3
        area += A
        moment += PEAKS[cell] * A + B / 3.0
    return moment / area


_vector_infer = np.vectorize(infer_scalar, otypes=[float])


def infer(E, dE):
    """Crisp fuzzy output on [-1, 1] for normalized error E and error rate dE.

    Scalars give a float; arrays (broadcast together) give an array of the same shape.
    """
    if np.ndim(E) == 0 and np.ndim(dE) == 0:
        return infer_scalar(E, dE)
    return _vector_infer(E, dE)


def small_signal_gain() -> float:
    """d infer / d E at the origin (the same for dE by symmetry), by exact evaluation."""
    h = 1e-6
    return (infer_scalar(h, 0.0) - infer_scalar(-h, 0.0)) / (2 * h)


__all__ = ["infer", "infer_scalar", "memberships", "PEAKS", "RULES", "small_signal_gain"]
