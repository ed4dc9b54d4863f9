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

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from auvms_drake.scenario import ConstantCurrent
from auvms_drake.physics.current import add_gauss_markov_current


def OceanCurrent(cfg):
    """The current block for a ConstantCurrent or GaussMarkovCurrent configuration."""
    builder = DiagramBuilder()
    if isinstance(cfg, ConstantCurrent):
        source = builder.AddSystem(ConstantVectorSource(np.asarray(cfg.velocity_W, dtype=float)))
        source.set_name("constant_current")
        builder.ExportOutput(source.get_output_port(), "velocity_W")
    else:
        # The same exact, seeded Gauss-Markov block as the 3-D current, in two dimensions.
        velocity = add_gauss_markov_current(
            builder, cfg.mean_W, cfg.stddev, cfg.max_deviation, cfg.time_constant, cfg.sample_period
        )
        builder.ExportOutput(velocity, "velocity_W")
    diagram = builder.Build()
    diagram.set_name("ocean_current")
    return diagram
