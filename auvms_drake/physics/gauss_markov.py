"""The exact discrete Gauss-Markov (Ornstein-Uhlenbeck) process, any dimension (no Drake).

Per component, with period h, time constant T, stationary standard deviation sigma:

    V[k+1] = mean + phi (V[k] - mean) + sigma sqrt(1 - phi^2) w[k],   phi = exp(-h / T),

w[k] ~ N(0, I). This samples dV = -(V - mean)/T dt + sigma sqrt(2/T) dW exactly at the
sample instants (no discretization error, whatever h/T): the stationary variance is sigma^2
and the autocorrelation at lag t_k is sigma^2 exp(-t_k / T). After the step each component
is held within mean +/- max_deviation (the bound is not part of the OU law; with
max_deviation >> sigma it almost never acts).
"""

from __future__ import annotations

import math

import numpy as np


def coefficients(time_constant, stddev, sample_period):
    """(phi, noise gain per component) of the exact discretization."""
    T = float(time_constant)
    h = float(sample_period)
    if not (T > 0 and math.isfinite(T)):
        raise ValueError(f"time_constant must be > 0, got {time_constant!r}")
    if not (h > 0 and math.isfinite(h)):
        raise ValueError(f"sample_period must be > 0, got {sample_period!r}")
    phi = math.exp(-h / T)
    return phi, np.asarray(stddev, dtype=float) * math.sqrt(1.0 - phi * phi)


def step(value, mean, phi, gain, w, max_deviation):
    """One exact OU step followed by the bound; a pure function of its arguments."""
    nxt = mean + phi * (np.asarray(value) - mean) + gain * np.asarray(w)
    return np.clip(nxt, mean - max_deviation, mean + max_deviation)
