"""The 3-D vehicle scenario (`kind: vehicle3d`): one dataclass tree whose branches mirror the diagram.

A scenario file whose top level says `kind: vehicle3d` is read with this schema instead of
the planar `auvms_drake.scenario.Scenario` (scenario_io picks the schema by that key; a file
without `kind`, or with `kind: planar`, is planar). docs/vehicles.md ("Scenario files")
gives the reason and the layout. Loaded with pydrake's `yaml_load_typed`, checked by
scenario_io's key/type walk and by `vehicle.scenario_checks` (ranges, sizes); sizes that
depend on the model (one joint torque per actuator, one thrust per thruster) are checked
when the plant is built (`vehicle.simulation`).

Branches, in the order signals flow through the diagram:

    model        -> MultibodyPlant (URDF/SDF, one floating vehicle body, a tool frame)
    water        -> add_water: Buoyancy, Drag, AddedMass (bodies given or from shapes)
    thrusters    -> Thrusters: allocation, limits, lag, Drake's Propeller
    current      -> OceanCurrent3D (constant or Gauss-Markov)
    disturbance  -> BodyWrench / constant world wrench on a body
    sensors      -> StateSensors (lag, seeded noise, sized from the plant)
    open_loop    -> constant sources: a body wrench or per-thruster thrusts; joint torques
    initial      -> the plant's initial state
    controller   -> the paper's laws on the tool point (vehicle/closed_loop.py), with --controller
    simulator    -> Drake's SimulatorConfig
    montecarlo, batch -> what `auvms montecarlo` draws, where batches run

The defaults are the shipped BlueROV2 Heavy + 4-DOF Reach-Alpha-like arm; every number comes
from `vehicle.bluerov2_heavy`, which cites its source. Frames: Drake's world W is z up; B is
the vehicle's body frame (FLU for the shipped model); wrenches and body velocities are in
Fossen's order [force; moment] = [X, Y, Z, K, M, N], [u, v, w, p, q, r]. SI units.
"""


import dataclasses as dc
import typing

from pydrake.systems.analysis import SimulatorConfig

from auvms_drake.control.trajectory3d import Trajectory3DConfig
from auvms_drake.scenario import BatchConfig, DisturbanceEstimatorConfig, FuzzyPIDConfig, MonteCarloConfig, PIDGains
from auvms_drake.vehicles import bluerov2_heavy as rov
from auvms_drake.physics.current import ConstantCurrent3D, GaussMarkovCurrent3D
from auvms_drake.physics.sensors import StateSensorConfig

KIND = "vehicle3d"


def _f(*values):
    return dc.field(default_factory=lambda: list(values))


# ---------------------------------------------------------------- model
@dc.dataclass
class ModelConfig:
    """The rigid bodies: a URDF or SDF model with one floating vehicle body.

    file: `package://auvms_drake/...` (the models shipped with auvms-drake), another
    `package://` URL (register its package.xml in `package_xmls`), or a file path
    (absolute, or relative to the working directory). vehicle_body: the floating body whose
    pose and body velocity are logged and plotted. tool_frame: the frame whose origin is the
    tool tip (the end-effector path); empty: none. joint_effort_limits: |tau| per actuator
    (N m or N), applied by a Saturation before the plant and the water (a URDF effort limit
    would be clamped inside the plant, unseen by the added-mass solve: docs/vehicles.md);
    empty: no limit.
    """

    file: str = rov.MODEL_URL
    package_xmls: typing.List[str] = dc.field(default_factory=list)
    vehicle_body: str = rov.VEHICLE_BODY
    tool_frame: str = rov.TCP_FRAME
    joint_effort_limits: typing.List[float] = dc.field(default_factory=lambda: [rov.JOINT_EFFORT_LIMIT] * len(rov.ARM_JOINTS))


# ---------------------------------------------------------------- water
@dc.dataclass
class Coefficients:
    """A body's hydrodynamic coefficients as given (water.HydroBody; docs/hydrodynamics.md).

    Fossen order [u, v, w, p, q, r], body components, about the point Br (p_BoBr_B).
    added_mass, linear_damping: 6 values (the diagonal) or 36 (the 6 x 6 matrix row by row),
    positive entries (Fossen's -X_udot, -X_u); quadratic_damping: 6 diagonal entries.
    volume (m^3) and the centre of buoyancy p_BoBc_B give the buoyancy rho V g at Bc.
    """

    body: str = ""
    volume: float = 0.0
    p_BoBc_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    p_BoBr_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    added_mass: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    linear_damping: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    quadratic_damping: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dc.dataclass
class Cylinder:
    """A solid cylinder on `body` (water.shapes.cylinder: strip theory, docs/hydrodynamics.md 5)."""

    body: str = ""
    radius: float = 0.02
    length: float = 0.1
    axis_B: typing.List[float] = _f(0.0, 0.0, 1.0)
    p_BoC_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    drag_coefficient: float = 1.2
    axial_drag_coefficient: float = 0.82


@dc.dataclass
class Sphere:
    """A sphere on `body` (water.shapes.sphere)."""

    body: str = ""
    radius: float = 0.1
    p_BoC_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    drag_coefficient: float = 0.47


@dc.dataclass
class Box:
    """A box with edges `size` along B's axes (water.shapes.box; rough, see its validity)."""

    body: str = ""
    size: typing.List[float] = _f(0.1, 0.1, 0.1)
    p_BoC_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    drag_coefficient: float = 1.05


@dc.dataclass
class Ellipsoid:
    """An ellipsoid with semi-axes along B's axes (water.shapes.ellipsoid: exact potential flow)."""

    body: str = ""
    semi_axes: typing.List[float] = _f(0.2, 0.1, 0.1)
    p_BoC_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    drag_coefficients: typing.List[float] = _f(0.2, 0.9, 0.9)


HydroBodyConfig = typing.Union[Coefficients, Cylinder, Sphere, Box, Ellipsoid]


def _bluerov2_bodies():
    """The shipped vehicle's coefficients ([2]-[4]) and its arm links as cylinders ([8.3])."""
    bodies = [
        Coefficients(
            body=rov.VEHICLE_BODY, volume=rov.VEHICLE_VOLUME, p_BoBc_B=list(rov.P_BOBCB_B),
            added_mass=list(rov.ADDED_MASS), linear_damping=list(rov.LINEAR_DAMPING),
            quadratic_damping=list(rov.QUADRATIC_DAMPING),
        )
    ]
    for name, (length, axis, centre) in rov.LINK_CYLINDERS.items():
        bodies.append(Cylinder(body=name, radius=rov.LINK_RADIUS, length=length, axis_B=list(axis),
                               p_BoC_B=list(centre), drag_coefficient=rov.LINK_DRAG_COEFFICIENT))
    return bodies


@dc.dataclass
class WaterConfig:
    """Buoyancy, drag and exact added mass of every listed body (auvms_drake.water.add_water).

    implementation: "separate" (Buoyancy, Drag, AddedMass: one system per effect, the
    design) or "fused" (WaterFused: the same forces in one system, tested equal to 1e-12,
    faster: docs/hydrodynamics.md 7). trim_float: add the massless float of
    vehicle.model.level_trim to the vehicle body, sized at the initial configuration so that
    the whole system is neutral and free of roll/pitch moment with the vehicle level
    (docs/vehicles.md, "Trim"). enabled false: no water at all (the system falls freely).
    Several entries for one body are combined (volumes add; water.shapes.combine).
    """

    enabled: bool = True
    density: float = rov.WATER_DENSITY
    implementation: str = "separate"
    trim_float: bool = True
    bodies: typing.List[HydroBodyConfig] = dc.field(default_factory=_bluerov2_bodies)


# ---------------------------------------------------------------- thrusters
@dc.dataclass
class ThrusterUnit:
    """One thruster (vehicle.thruster_layout.Thruster): a point T on `body`, a forward axis,
    its own forward/reverse limits (N) and first-order lag (s; all > 0 or all 0)."""

    name: str = ""
    body: str = rov.VEHICLE_BODY
    p_BoT_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    axis_B: typing.List[float] = _f(1.0, 0.0, 0.0)
    max_forward: float = rov.T200_MAX_FORWARD
    max_reverse: float = rov.T200_MAX_REVERSE
    time_constant: float = rov.T200_TIME_CONSTANT
    moment_ratio: float = 0.0


def _bluerov2_thrusters():
    return [ThrusterUnit(t.name, t.body, list(map(float, t.p_BoT_B)), list(map(float, t.axis_B)), t.max_forward,
                         t.max_reverse, t.time_constant, t.moment_ratio) for t in rov.thrusters()]


@dc.dataclass
class ThrustersConfig:
    """The thrusters (at least one); the allocation matrix is computed from their poses."""

    units: typing.List[ThrusterUnit] = dc.field(default_factory=_bluerov2_thrusters)


# ---------------------------------------------------------------- disturbance
@dc.dataclass
class WrenchDisturbance:
    """A constant external wrench [fx, fy, fz, mx, my, mz] (N, N m; Fossen order) on `body`
    at the point Q (p_BoQ_B), moment about Q. frame "world": fixed in W whatever the
    attitude (a steady push); "body": fixed in B, turning with it (a tether at a fitting);
    "none": no disturbance."""

    frame: str = "world"
    body: str = rov.VEHICLE_BODY
    p_BoQ_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    wrench: typing.List[float] = _f(2.0, 1.0, 0.0, 0.0, 0.0, 0.05)


# ---------------------------------------------------------------- commands & start
@dc.dataclass
class OpenLoopCommand3D:
    """Constant commands for `--controller none`.

    thruster_command "wrench": `wrench_B` [X, Y, Z, K, M, N] (N, N m, about Bo in B)
    through the allocation (pinv and direction-keeping scaling); "thrust": `thrust`, one
    value per thruster in the order of thrusters.units (N, + forward), through the limits.
    joint_torques: one per actuator (N m), through model.joint_effort_limits; empty: the
    constant torques that hold the arm against its weight and buoyancy at the initial
    configuration with the vehicle level (zero at the shipped model's hanging rest).
    """

    thruster_command: str = "wrench"
    wrench_B: typing.List[float] = _f(20.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    thrust: typing.List[float] = dc.field(default_factory=list)
    joint_torques: typing.List[float] = dc.field(default_factory=list)


@dc.dataclass
class InitialState3D:
    """The start: the vehicle's pose and body velocity, the joints'.

    p_WBo (m) and rpy_WB (rad; Drake's RollPitchYaw, R_WB = Rz(yaw) Ry(pitch) Rx(roll)) of
    the vehicle body; twist_B its body velocity [u, v, w, p, q, r] (m/s, rad/s, in B).
    joint_positions: one value per position of the other joints, in the plant's order
    (the timeseries' q_names after the vehicle's seven); the shipped model's is the arm's
    hanging rest (E, D, C, B), where zero joint torque holds it. joint_velocities: one per
    joint velocity; empty: zero.
    """

    p_WBo: typing.List[float] = _f(0.0, 0.0, 0.0)
    rpy_WB: typing.List[float] = _f(0.0, 0.0, 0.0)
    twist_B: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    joint_positions: typing.List[float] = dc.field(default_factory=lambda: list(rov.HANGING_ARM_POSITIONS))
    joint_velocities: typing.List[float] = dc.field(default_factory=list)


# ---------------------------------------------------------------- controller
def _per_axis(value, m=3):
    return dc.field(default_factory=lambda: [value] * m)


def _fuzzy_3d():
    # The planar defaults (eq. 34's linear-average reading, scenario.FuzzyPIDConfig) on each of
    # the three axes: the gains are per unit of task error and acceleration, not of the plant.
    return FuzzyPIDConfig(Ke=[10.0] * 3, Kd=[10.0 / 3.0] * 3, K1=[0.3] * 3, K2=[0.9] * 3)


def _nlpid_3d():
    return PIDGains(KP=[3.4] * 3, KI=[4.0] * 3, KD=[1.0] * 3)


def _lpid_3d():
    # The planar rule (scenario._lpid_gains, docs/control.md), applied to this plant and fixed
    # before the uncertain comparison: KP = KI = k, KD = 0.12 k, the smallest k of
    # {200, 500, 1000, 2000} whose run in scenario bluerov2_ideal keeps the max error after
    # 5 s below 5 mm. Measured (docs/results.md section 8): k = 200 gives 0.14 / 0.30 / 0.95 mm
    # (x / y / z), so k = 200 (k = 500 oscillates and diverges there at t = 33.7 s).
    return PIDGains(KP=[200.0] * 3, KI=[200.0] * 3, KD=[24.0] * 3, integral_limit=1.0)


@dc.dataclass
class PostureConfig:
    """The null-space posture loop (redundancy resolution, docs/control.md section 9).

    PID on the vehicle's attitude error (roll and pitch to level, heading to its initial
    value; an SO(3) error, rad) and on every arm joint's error to its nominal (the initial
    joint positions), as accelerations through the nominal inverse dynamics, projected so
    that the end effector does not feel them. Gains 1/s^2, 1/s, 1/s^3; a single number fills
    every joint. integral_limit bounds each integrated error (rad s).
    """

    attitude_kp: typing.List[float] = _f(4.0, 4.0, 4.0)
    attitude_kd: typing.List[float] = _f(4.0, 4.0, 4.0)
    attitude_ki: typing.List[float] = _f(2.0, 2.0, 2.0)
    joint_kp: typing.List[float] = _f(4.0)
    joint_kd: typing.List[float] = _f(4.0)
    joint_ki: typing.List[float] = _f(2.0)
    integral_limit: float = 1.0


# The task axes of each controller.task, in order (docs/control.md 10.2, 10.3).
TASK_AXES = {"position": ("x", "y", "z"), "pose": ("x", "y", "z", "rx", "ry", "rz")}


@dc.dataclass
class VehicleEstimatorConfig(DisturbanceEstimatorConfig):
    """The disturbance estimator (the planar branch's keys) and, for the pose task's three
    orientation axes, the initial estimate's range there: orientation_initial_range (N m;
    initial_range is in N, for the force axes). The pose task needs s_coupling 0
    (docs/control.md 10.3: with 1, Lambda^-1 carries the orientation feedback into every
    axis's estimate and the loop diverges or errs by 0.2 rad; measured)."""

    orientation_initial_range: float = 1e-4


@dc.dataclass
class VehicleControllerConfig:
    """The paper's three laws on the 3-D vehicle (issue 11; docs/control.md section 9).

    task "position": the tool point p_WT (model.tool_frame), three axes [x, y, z] of W;
    "pose": six axes [x, y, z, rx, ry, rz], the tool point and the tool frame's orientation
    error from its initial orientation (an SO(3) rotation vector in W, rad), which it holds
    (control/pose_reference.py; docs/control.md 10.3; scenario bluerov2_pose).
    Kc, Lambda, Gamma, fuzzy, nlpid, lpid: per task axis (3 or 6 values), as the planar
    controller's; on orientation axes in rad, N m (Gamma: N m s/rad, lpid: N m/rad).
    uncertainty: the nominal model holds `uncertainty` x the true inertias, added mass,
    damping and buoyancy (0.8: the paper's 20 %); uncertainty_factors overrides one
    category (control/nominal_plant.UNCERTAINTY_CATEGORIES). period: the control sample (s).
    trajectory: the tool's desired path, offsets from its initial point (control/trajectory3d.py).
    """

    period: float = 0.01
    task: str = "position"
    Kc: typing.List[float] = _per_axis(5.0)
    Lambda: typing.List[float] = _per_axis(3.0)
    Gamma: typing.List[float] = _per_axis(2.0)
    uncertainty: float = 0.8
    uncertainty_factors: typing.Dict[str, float] = dc.field(default_factory=dict)
    fuzzy: FuzzyPIDConfig = dc.field(default_factory=_fuzzy_3d)
    lpid: PIDGains = dc.field(default_factory=_lpid_3d)
    nlpid: PIDGains = dc.field(default_factory=_nlpid_3d)
    estimator: VehicleEstimatorConfig = dc.field(default_factory=VehicleEstimatorConfig)
    posture: PostureConfig = dc.field(default_factory=PostureConfig)
    trajectory: Trajectory3DConfig = dc.field(default_factory=Trajectory3DConfig)
    # "blocks": one LeafSystem per block (vehicle/closed_loop.py), drawn by name in the
    # diagram graph. "fused": the same functions in one LeafSystem
    # (control/fused_general_controller.py), bit-identical outputs, faster: for batches.
    implementation: str = "blocks"


def _default_simulator():
    # Fixed-step RK3 at 10 ms, as the planar scenario and vehicle/open_loop.py: every lag
    # is >= 10 ms and the sensors sample at 100 Hz anyway (docs/vehicles.md: accuracy of
    # the step, 4.5e-6 m after 10 s against an error-controlled reference).
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=0.01, accuracy=1e-4, use_error_control=False)


@dc.dataclass
class VehicleScenario:
    """A whole 3-D run: the model, what acts on it, its start, and how to simulate and log."""

    kind: str = KIND
    name: str = "bluerov2_heavy_alpha"
    seed: int = 0
    duration: float = 60.0
    log_period: float = 0.01
    model: ModelConfig = dc.field(default_factory=ModelConfig)
    water: WaterConfig = dc.field(default_factory=WaterConfig)
    thrusters: ThrustersConfig = dc.field(default_factory=ThrustersConfig)
    current: typing.Union[GaussMarkovCurrent3D, ConstantCurrent3D] = dc.field(default_factory=GaussMarkovCurrent3D)
    disturbance: WrenchDisturbance = dc.field(default_factory=WrenchDisturbance)
    sensors: StateSensorConfig = dc.field(default_factory=StateSensorConfig)
    open_loop: OpenLoopCommand3D = dc.field(default_factory=OpenLoopCommand3D)
    initial: InitialState3D = dc.field(default_factory=InitialState3D)
    controller: VehicleControllerConfig = dc.field(default_factory=VehicleControllerConfig)
    simulator: SimulatorConfig = dc.field(default_factory=_default_simulator)
    # `auvms montecarlo` (the planar branch's distributions: a model factor per uncertainty
    # category, the horizontal current's speed and direction, the disturbance wrench's scale,
    # the seed) and where batches run: studies/montecarlo.py, docs/batch.md.
    montecarlo: MonteCarloConfig = dc.field(default_factory=MonteCarloConfig)
    batch: BatchConfig = dc.field(default_factory=BatchConfig)


__all__ = [
    "KIND", "VehicleScenario", "ModelConfig", "WaterConfig", "Coefficients", "Cylinder", "Sphere", "Box",
    "Ellipsoid", "ThrusterUnit", "VehicleControllerConfig", "VehicleEstimatorConfig", "PostureConfig", "ThrustersConfig", "WrenchDisturbance", "OpenLoopCommand3D", "InitialState3D",
]
