"""Sensors for whatever state a MultibodyPlant has: lag and seeded noise, sized from the plant.

On the plant state x = [q; v] (nq + nv channels, named by GetPositionNames /
GetVelocityNames):

    T_i y_i' = x_i - y_i                       first-order sensor dynamics per channel
    z[k]     = y(t_k) + sigma .* n[k]          n[k] ~ N(0, I) from a Drake RandomSource,
                                               held for one sample period

except for a floating body's attitude quaternion, which is lagged component-wise, renormalised
and turned by a small body-frame rotation dtheta ~ N(0, sigma_att^2 I) (attitude_noise.py):
additive noise would leave the unit sphere. The quaternion's noise standard deviations sit in
its qx, qy, qz slots of `sigma_q` (rad, about B's x, y, z); its qw slot is 0. The
renormalisation makes the lagged attitude a good approximation of a lag on SO(3) when the
body turns little within T (exact at rest).

Seeded through the diagram's random context: `diagram.SetRandomContext(context,
RandomGenerator(seed))` draws every RandomSource's seed, so one seed gives one run. The lag
starts at zero unless set: call `set_initial_state(context, x0)` (required with a quaternion,
which cannot be normalised from zero).

Noise levels by channel kind (StateSensorConfig), from each joint's type:
    quaternion_floating  q: attitude (rad, as a rotation), position (m); v: angular_rate, linear_rate
    rpy_floating         q: attitude (rad, additive on rpy), position;   v: angular_rate, linear_rate
    planar               q: position, position, attitude;               v: linear, linear, angular
    revolute, screw, universal:  joint_angle / joint_rate;  prismatic: position / linear_rate
    ball_rpy             q: attitude x3;  v: angular_rate x3
    a revolute joint of the vehicle's base (`base_joints`, the heading of a planar base):
                         q: attitude;  v: angular_rate
or given per channel (noise_std_q, noise_std_v, nq and nv values). The lag's time constants
are time_constant_q on every q channel and time_constant_v on every v channel, or given per
channel (time_constants_q, time_constants_v).

The noise is one RandomSource of nq + nv standard normals per sample, scaled by
[sigma_q; sigma_v]: the draws depend only on the seed, nq + nv and the sample period. 

Block `StateSensors` (Diagram: C++ blocks, plus one Python LeafSystem when the plant has a
quaternion):
    input  state (nq + nv)        true plant [q; v]
    output q_measured (nq)        measured positions (quaternions unit-norm)
    output v_measured (nv)        measured velocities
    output state_true (nq + nv)   the input, unchanged (ground truth beside the measurement)
"""

# No `from __future__ import annotations`: the config dataclasses here are loaded by pydrake's
# yaml_load_typed (scenario/tree.py), which needs their field types as types, not strings.

import dataclasses as dc
import math
import typing

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.multibody.tree import JointIndex
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    FirstOrderLowPassFilter,
    Gain,
    PassThrough,
    RandomSource,
)

from auvms_drake.physics.attitude_noise import perturb


@dc.dataclass
class StateSensorConfig:
    """Sensor lag and noise. Defaults (OPEN, as the planar model's): a 10 ms lag; 1 mrad
    attitude, 1 mm position, 0.1 mrad joint encoders; 2 mrad/s, 2 mm/s, 1 mrad/s rates."""

    dynamics_enabled: bool = True
    noise_enabled: bool = True
    time_constant_q: float = 0.01
    time_constant_v: float = 0.01
    attitude_std: float = 1e-3
    position_std: float = 1e-3
    joint_angle_std: float = 1e-4
    angular_rate_std: float = 2e-3
    linear_rate_std: float = 2e-3
    joint_rate_std: float = 1e-3
    noise_std_q: typing.List[float] = dc.field(default_factory=list)  # nq values overrides the kinds
    noise_std_v: typing.List[float] = dc.field(default_factory=list)  # nv values
    sample_period: float = 0.01
    time_constants_q: typing.List[float] = dc.field(default_factory=list)  # nq values override time_constant_q
    time_constants_v: typing.List[float] = dc.field(default_factory=list)  # nv values override time_constant_v


# joint type -> (kinds of its q entries, kinds of its v entries); "quat" is the 4-slot block
_KINDS = {
    "quaternion_floating": (["quat"] * 4 + ["position"] * 3, ["angular_rate"] * 3 + ["linear_rate"] * 3),
    "rpy_floating": (["attitude"] * 3 + ["position"] * 3, ["angular_rate"] * 3 + ["linear_rate"] * 3),
    "planar": (["position", "position", "attitude"], ["linear_rate", "linear_rate", "angular_rate"]),
    "revolute": (["joint_angle"], ["joint_rate"]),
    "screw": (["joint_angle"], ["joint_rate"]),
    "universal": (["joint_angle"] * 2, ["joint_rate"] * 2),
    "prismatic": (["position"], ["linear_rate"]),
    "ball_rpy": (["attitude"] * 3, ["angular_rate"] * 3),
    "weld": ([], []),
}


def quaternion_starts(plant):
    """Indices in q where a quaternion [qw, qx, qy, qz] of a floating joint begins."""
    starts = []
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        if joint.type_name() == "quaternion_floating":
            starts.append(joint.position_start())
    return sorted(starts)


def _joint_kinds(joint, base_joints):
    """(q kinds, v kinds) of one joint; a revolute joint of the vehicle's base turns the
    vehicle: attitude, not a joint angle."""
    if joint.name() in base_joints and joint.type_name() == "revolute":
        return ["attitude"], ["angular_rate"]
    return _KINDS.get(joint.type_name())


def channel_kinds(plant, base_joints=()):
    """(kind of each q entry (nq), kind of each v entry (nv)) from the joint types, as in the
    table above ("quat" for a quaternion's four slots); ValueError for an unknown joint type.
    base_joints: names of the joints that carry the vehicle (a planar base's x, y, yaw)."""
    q_kinds, v_kinds = [""] * plant.num_positions(), [""] * plant.num_velocities()
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        kinds = _joint_kinds(joint, base_joints)
        if kinds is None:
            raise ValueError(f"joint '{joint.name()}' of type '{joint.type_name()}': no channel kinds known")
        for k, kind in enumerate(kinds[0]):
            q_kinds[joint.position_start() + k] = kind
        for k, kind in enumerate(kinds[1]):
            v_kinds[joint.velocity_start() + k] = kind
    return q_kinds, v_kinds


def channel_noise_std(plant, cfg: StateSensorConfig, base_joints=()):
    """(sigma_q (nq), sigma_v (nv)) from the joint types (channel_kinds), or cfg's
    per-channel lists."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    for key in ("attitude_std", "position_std", "joint_angle_std", "angular_rate_std", "linear_rate_std", "joint_rate_std"):
        value = getattr(cfg, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            raise ValueError(f"sensors.{key} must be a finite number >= 0, got {value!r}")
    sigma_q, sigma_v = np.zeros(nq), np.zeros(nv)
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        kinds = _joint_kinds(joint, base_joints)
        if kinds is None:
            raise ValueError(
                f"joint '{joint.name()}' of type '{joint.type_name()}': no sensor noise kinds known; "
                "give noise_std_q and noise_std_v per channel"
            )
        q_kinds, v_kinds = kinds
        for k, kind in enumerate(q_kinds):
            if kind == "quat":
                sigma_q[joint.position_start() + k] = 0.0 if k == 0 else cfg.attitude_std
            else:
                sigma_q[joint.position_start() + k] = getattr(cfg, kind + "_std")
        for k, kind in enumerate(v_kinds):
            sigma_v[joint.velocity_start() + k] = getattr(cfg, kind + "_std")
    if len(cfg.noise_std_q):
        sigma_q = _sized(cfg.noise_std_q, nq, "noise_std_q")
    if len(cfg.noise_std_v):
        sigma_v = _sized(cfg.noise_std_v, nv, "noise_std_v")
    for start in quaternion_starts(plant):
        if sigma_q[start] != 0.0:
            raise ValueError(f"noise_std_q[{start}] is a quaternion's qw slot: it must be 0 (attitude noise is a rotation)")
    return sigma_q, sigma_v


class AttitudeAwareNoise(LeafSystem):
    """Adds position noise; for each quaternion block renormalises and turns it.

    input  q (nq)          lagged positions
    input  noise_q (nq)    sigma-scaled standard normal samples (unconnected: none)
    output q_measured (nq)
    """

    def __init__(self, nq, starts):
        super().__init__()
        self._nq = nq
        self._starts = list(starts)
        self._q = self.DeclareVectorInputPort("q", nq)
        self._noise = self.DeclareVectorInputPort("noise_q", nq)
        self.DeclareVectorOutputPort("q_measured", nq, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()})

    def _calc(self, context, output):
        q = self._q.Eval(context).tolist()
        n = self._noise.Eval(context).tolist() if self._noise.HasValue(context) else [0.0] * self._nq
        out = [a + b for a, b in zip(q, n)]
        for s in self._starts:
            out[s:s + 4] = perturb(q[s:s + 4], n[s + 1:s + 4])
        output.SetFromVector(out)


class StateSensors(Diagram):
    """The sensor block for `plant` (finalized); ports in the module docstring.
    base_joints: the joints of a planar vehicle base (their revolute heading is an attitude)."""

    def __init__(self, plant, cfg: StateSensorConfig | None = None, base_joints=()):
        super().__init__()
        cfg = StateSensorConfig() if cfg is None else cfg
        nq, nv = plant.num_positions(), plant.num_velocities()
        n = nq + nv
        self.position_names = list(plant.GetPositionNames())
        self.velocity_names = list(plant.GetVelocityNames())
        self.sigma_q, self.sigma_v = channel_noise_std(plant, cfg, base_joints)
        starts = quaternion_starts(plant)
        if not (cfg.sample_period > 0 and math.isfinite(cfg.sample_period)):
            raise ValueError(f"sensors.sample_period must be > 0, got {cfg.sample_period!r}")
        builder = DiagramBuilder()
        truth = builder.AddSystem(PassThrough(n))
        truth.set_name("state_true")
        if cfg.dynamics_enabled:
            tc = np.concatenate([channel_time_constants(cfg.time_constant_q, cfg.time_constants_q, nq, "time_constants_q"),
                                 channel_time_constants(cfg.time_constant_v, cfg.time_constants_v, nv, "time_constants_v")])
            if not (tc > 0).all():
                raise ValueError(f"sensor time constants must be > 0, got {tc.tolist()}")
            lag = builder.AddSystem(FirstOrderLowPassFilter(tc))
        else:
            lag = builder.AddSystem(PassThrough(n))
        lag.set_name("sensor_dynamics")
        self._lag = lag if cfg.dynamics_enabled else None
        builder.Connect(truth.get_output_port(), lag.get_input_port())
        split = builder.AddSystem(Demultiplexer([nq, nv]))
        split.set_name("split_q_v")
        builder.Connect(lag.get_output_port(), split.get_input_port())
        q_out, v_out = split.get_output_port(0), split.get_output_port(1)
        noise_q = None
        if cfg.noise_enabled:
            noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, n, cfg.sample_period))
            noise.set_name("sensor_noise")
            scale = builder.AddSystem(Gain(np.concatenate([self.sigma_q, self.sigma_v])))
            scale.set_name("noise_std")
            builder.Connect(noise.get_output_port(), scale.get_input_port())
            noise_split = builder.AddSystem(Demultiplexer([nq, nv]))
            noise_split.set_name("split_noise")
            builder.Connect(scale.get_output_port(), noise_split.get_input_port())
            add_v = builder.AddSystem(Adder(2, nv))
            add_v.set_name("add_velocity_noise")
            builder.Connect(v_out, add_v.get_input_port(0))
            builder.Connect(noise_split.get_output_port(1), add_v.get_input_port(1))
            v_out = add_v.get_output_port()
            noise_q = noise_split.get_output_port(0)
        if starts:
            attitude = builder.AddSystem(AttitudeAwareNoise(nq, starts))
            attitude.set_name("attitude_noise")
            builder.Connect(q_out, attitude.get_input_port(0))
            if noise_q is not None:
                builder.Connect(noise_q, attitude.get_input_port(1))
            q_out = attitude.get_output_port()
        elif noise_q is not None:
            add_q = builder.AddSystem(Adder(2, nq))
            add_q.set_name("add_position_noise")
            builder.Connect(q_out, add_q.get_input_port(0))
            builder.Connect(noise_q, add_q.get_input_port(1))
            q_out = add_q.get_output_port()
        builder.ExportInput(truth.get_input_port(), "state")
        builder.ExportOutput(q_out, "q_measured")
        builder.ExportOutput(v_out, "v_measured")
        builder.ExportOutput(truth.get_output_port(), "state_true")
        builder.BuildInto(self)
        self.set_name("sensors")

    def set_initial_state(self, root_context, x0):
        """Starts the lag at x0 (usually the plant's initial [q; v]); no-op without a lag."""
        if self._lag is not None:
            self._lag.set_initial_output_value(self._lag.GetMyMutableContextFromRoot(root_context), np.asarray(x0, dtype=float))


def channel_time_constants(common, per_channel, n, where):
    """The lag's n time constants: the per-channel list when given, else `common` on each."""
    if len(per_channel):
        return _sized(per_channel, n, where)
    return np.full(n, float(common))


def _sized(values, n, where):
    a = np.asarray(values, dtype=float).reshape(-1)
    if a.shape != (n,):
        raise ValueError(f"sensors.{where} must have {n} values (one per channel), got {a.size}")
    if not np.isfinite(a).all() or (a < 0).any():
        raise ValueError(f"sensors.{where} must be finite and >= 0, got {a.tolist()}")
    return a
