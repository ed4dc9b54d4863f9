"""The planar AUVMS's sensors: the general StateSensors (vehicle/sensors.py) with the
scenario's per-channel lists.

    T_i y_i' = x_i - y_i                 (first-order sensor dynamics per channel)
    z[k]     = y(t_k) + sigma .* n[k]    (n[k] ~ N(0, I), held for one sample period)

on the plant state x = [q; v] = [x, y, psi, th1, th2] and their rates. The general block
would size sigma from the joint kinds (prismatic x, y: position; revolute psi: joint angle);
the planar scenario gives every channel instead (`SensorConfig`: heading 1 mrad, encoders
0.1 mrad), so `planar_sensor_config` passes its lists through as per-channel overrides. The
noise is the general block's single RandomSource of nq + nv = 10 standard normals per sample,
scaled and added channel by channel: the same draws and the same sums as the planar block it
replaced (one 10-wide Adder), so seeded runs are unchanged.

Block (vehicle.sensors.StateSensors, named "sensors"):
    input  state (10)        true plant [q; v]
    output q_measured (5)    m, m, rad, rad, rad
    output v_measured (5)    m/s, m/s, rad/s, rad/s, rad/s
    output state_true (10)   the input, unchanged
"""

from __future__ import annotations

from auvms_drake.scenario import SensorConfig
from auvms_drake.physics.sensors import StateSensorConfig, StateSensors


def planar_sensor_config(cfg: SensorConfig) -> StateSensorConfig:
    """The general sensor configuration with the planar scenario's per-channel values."""
    return StateSensorConfig(
        dynamics_enabled=cfg.dynamics_enabled,
        noise_enabled=cfg.noise_enabled,
        time_constants_q=list(cfg.time_constant_q),
        time_constants_v=list(cfg.time_constant_v),
        noise_std_q=list(cfg.noise_std_q),
        noise_std_v=list(cfg.noise_std_v),
        sample_period=cfg.sample_period,
    )


def Sensors(plant, cfg: SensorConfig):
    """The sensor block of the planar plant; ports in the module docstring."""
    return StateSensors(plant, planar_sensor_config(cfg))
