"""Ocean current: a uniform water velocity in the world frame W.

Constant: `velocity_W` (m/s), a C++ ConstantVectorSource.

Gauss-Markov (Ornstein-Uhlenbeck), sampled exactly every h = sample_period:

    V[k+1] = mean + phi (V[k] - mean) + stddev sqrt(1 - phi^2) w[k],   phi = exp(-h / T)

with w[k] ~ N(0, I) from a seeded Drake RandomSource. This is the exact discretization of
dV = -(V - mean)/T dt + stddev sqrt(2/T) dW: it reverts to the mean with time constant T,
its stationary standard deviation is `stddev` whatever h is, and for h << T the increment
is the Euler-Maruyama one, stddev sqrt(2/T) sqrt(h) w (scaled by sqrt(dt), unlike UUV
Simulator's). Each component is then held within mean +/- max_deviation. It starts at the
mean. The current is piecewise constant between samples; the force of the water's own
acceleration (Froude-Krylov) is neglected, as for a slowly varying current.

Block `OceanCurrent` (Diagram):
    output velocity_W (2)   m/s, in W
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, RandomSource

from auvms_drake.scenario import ConstantCurrent, GaussMarkovCurrent


def gauss_markov_coefficients(time_constant, stddev, sample_period):
    """(phi, noise gain per axis) of the exact discretization."""
    phi = math.exp(-sample_period / time_constant)
    return phi, np.asarray(stddev, dtype=float) * math.sqrt(1.0 - phi * phi)


def gauss_markov_step(value, mean, phi, gain, w, max_deviation):
    """One exact OU step followed by the bound; pure function of its arguments."""
    nxt = mean + phi * (value - mean) + gain * w
    return np.clip(nxt, mean - max_deviation, mean + max_deviation)


class GaussMarkovVelocity(LeafSystem):
    """Discrete Gauss-Markov state, updated every sample_period.

    input  noise (2)        standard normal samples (from a RandomSource)
    output velocity_W (2)   m/s (the discrete state)
    """

    def __init__(self, cfg: GaussMarkovCurrent):
        super().__init__()
        self._mean = np.asarray(cfg.mean_W, dtype=float)
        self._dev = np.asarray(cfg.max_deviation, dtype=float)
        self._phi, self._gain = gauss_markov_coefficients(cfg.time_constant, cfg.stddev, cfg.sample_period)
        self._noise = self.DeclareVectorInputPort("noise", 2)
        state = self.DeclareDiscreteState(self._mean)
        self.DeclarePeriodicDiscreteUpdateEvent(cfg.sample_period, 0.0, self._update)
        self.DeclareStateOutputPort("velocity_W", state)

    def _update(self, context, discrete_state):
        value = context.get_discrete_state_vector().get_value()
        discrete_state.set_value(
            gauss_markov_step(value, self._mean, self._phi, self._gain, self._noise.Eval(context), self._dev)
        )


def OceanCurrent(cfg):
    """The current block for a ConstantCurrent or GaussMarkovCurrent configuration."""
    builder = DiagramBuilder()
    if isinstance(cfg, ConstantCurrent):
        source = builder.AddSystem(ConstantVectorSource(np.asarray(cfg.velocity_W, dtype=float)))
        source.set_name("constant_current")
        builder.ExportOutput(source.get_output_port(), "velocity_W")
    else:
        noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, 2, cfg.sample_period))
        noise.set_name("current_noise")
        gm = builder.AddSystem(GaussMarkovVelocity(cfg))
        gm.set_name("gauss_markov")
        builder.Connect(noise.get_output_port(), gm.get_input_port())
        builder.ExportOutput(gm.get_output_port(), "velocity_W")
    diagram = builder.Build()
    diagram.set_name("ocean_current")
    return diagram
