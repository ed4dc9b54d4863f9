"""Sensors: the measured configuration and velocity.

    T_i y_i' = x_i - y_i                 (first-order sensor dynamics per channel)
    z[k]     = y(t_k) + sigma .* n[k]    (n[k] ~ N(0, I), held for one sample period)

on the plant state x = [q; v] (channels [x, y, psi, th1, th2] and their rates). The noise
comes from a Drake RandomSource, seeded through the diagram's random context, so one seed
gives one run. The true state stays available on `state_true`.

Block `Sensors` (Diagram of C++ blocks):
    input  state (10)        true plant [q; v]
    output q_measured (5)    m, m, rad, rad, rad
    output v_measured (5)    m/s, m/s, rad/s, rad/s, rad/s
    output state_true (10)   the input, unchanged
"""

from __future__ import annotations

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    FirstOrderLowPassFilter,
    Gain,
    PassThrough,
    RandomSource,
)

from auvms_drake.scenario import SensorConfig


def Sensors(cfg: SensorConfig):
    """The sensor block; see the module docstring for its ports."""
    builder = DiagramBuilder()
    truth = builder.AddSystem(PassThrough(10))
    truth.set_name("state_true")
    if cfg.dynamics_enabled:
        lag = builder.AddSystem(FirstOrderLowPassFilter(np.array(cfg.time_constant_q + cfg.time_constant_v)))
    else:
        lag = builder.AddSystem(PassThrough(10))
    lag.set_name("sensor_dynamics")
    builder.Connect(truth.get_output_port(), lag.get_input_port())
    measured = lag.get_output_port()
    if cfg.noise_enabled:
        noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, 10, cfg.sample_period))
        noise.set_name("sensor_noise")
        scale = builder.AddSystem(Gain(np.array(cfg.noise_std_q + cfg.noise_std_v)))
        scale.set_name("noise_std")
        add = builder.AddSystem(Adder(2, 10))
        add.set_name("add_noise")
        builder.Connect(noise.get_output_port(), scale.get_input_port())
        builder.Connect(measured, add.get_input_port(0))
        builder.Connect(scale.get_output_port(), add.get_input_port(1))
        measured = add.get_output_port()
    split = builder.AddSystem(Demultiplexer([5, 5]))
    split.set_name("split_q_v")
    builder.Connect(measured, split.get_input_port())
    builder.ExportInput(truth.get_input_port(), "state")
    builder.ExportOutput(split.get_output_port(0), "q_measured")
    builder.ExportOutput(split.get_output_port(1), "v_measured")
    builder.ExportOutput(truth.get_output_port(), "state_true")
    diagram = builder.Build()
    diagram.set_name("sensors")
    return diagram
