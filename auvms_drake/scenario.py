"""The scenario: one dataclass tree whose branches mirror the diagram's blocks.

Every number a run depends on lives here, loaded from YAML with pydrake's
`yaml_load_typed` (Drake's own convention, as in hardware_sim). Values the paper gives are
cited as "Appendix A" or by section; values the paper leaves open (PAPER.md section 7) are
marked OPEN with the reason for the choice, and `docs/modeling.md` explains each.

Units are SI throughout (m, s, kg, N, N m, rad). Suffix `_W` means world (Earth-fixed)
frame, `_B` the hull's body frame.
"""


import dataclasses as dc
import math
import typing

from pydrake.systems.analysis import SimulatorConfig

from auvms_drake.control.trajectory import TrajectoryConfig


def _f(*values):
    """A list default (dataclasses need a factory for mutable defaults)."""
    return dc.field(default_factory=lambda: list(values))


# ---------------------------------------------------------------- ocean current
@dc.dataclass
class ConstantCurrent:
    """A uniform, steady current (PAPER.md section 5: (0.2, 0.1) m/s)."""

    velocity_W: typing.List[float] = _f(0.2, 0.1)


@dc.dataclass
class GaussMarkovCurrent:
    """First-order Gauss-Markov (Ornstein-Uhlenbeck) current that reverts to its mean.

    dV = -(V - mean_W) / time_constant dt + sqrt(2 / time_constant) stddev dW, sampled
    exactly every `sample_period` (see current.py). `stddev` is the stationary standard
    deviation per axis; each component stays within mean_W +/- max_deviation.
    """

    mean_W: typing.List[float] = _f(0.2, 0.1)
    time_constant: float = 20.0
    stddev: typing.List[float] = _f(0.03, 0.03)
    max_deviation: typing.List[float] = _f(math.inf, math.inf)
    sample_period: float = 0.1


# ---------------------------------------------------------------- hydrodynamics
@dc.dataclass
class HydrodynamicDragConfig:
    """Linear + quadratic damping on velocity relative to the current (Appendix A).

    Vehicle coefficients are entries of Fossen's D(nu_r), positive (kg/s, kg/m, ...).
    Link coefficients [axial, normal, rotational] are linear damping acting at each link's
    centre, in N s/m, N s/m and N m s/rad (the paper prints them without units).
    """

    enabled: bool = True
    Xu: float = 70.0
    Xuu: float = 100.0
    Yv: float = 100.0
    Yvv: float = 200.0
    Yr: float = 40.0
    Yrr: float = 80.0
    Nv: float = 30.0
    Nvv: float = 60.0
    Nr: float = 50.0
    Nrr: float = 100.0
    link1: typing.List[float] = _f(0.5, 1.5, 0.5)
    link2: typing.List[float] = _f(0.3, 0.9, 0.3)


@dc.dataclass
class AddedMassConfig:
    """Diagonal added mass [surge, sway, yaw] per body, magnitudes (kg, kg, kg m^2).

    Hull: Appendix A (Xudot, Yvdot, Nrdot). Links: the paper gives none, so 0 by default;
    the block handles any value (strip theory gives rho pi r^2 L ~ 0.9 kg normal to link 1).
    """

    enabled: bool = True
    hull: typing.List[float] = _f(30.0, 80.0, 30.0)
    link1: typing.List[float] = _f(0.0, 0.0, 0.0)
    link2: typing.List[float] = _f(0.0, 0.0, 0.0)


@dc.dataclass
class WaterConfig:
    """Which implementation computes drag and added mass of the planar AUVMS (same
    equations, tested equal; docs/modeling.md, section 5):

    - "planar_fast": the hand-expanded block of hydrodynamics.py (scalar float math for
      this plant's five coordinates): the fastest, the default.
    - "general": the general water systems of auvms_drake.water (Drag, AddedMass), given
      drag and added_mass above as HydroBody parameters (planar/general_water.py).
    - "fused": the same general laws in one system (water.WaterFused).
    """

    implementation: str = "planar_fast"


# ---------------------------------------------------------------- actuators
@dc.dataclass
class Thruster:
    """One horizontal thruster: its position [x, y]_B (m) and the angle of its thrust axis
    from the hull's x axis (deg)."""

    position_B: typing.List[float] = _f(0.0, 0.0)
    direction_deg: float = 0.0


def _default_thrusters():
    return [
        Thruster([-0.4, 0.1], 0.0),   # T1 port stern, surge
        Thruster([-0.4, -0.1], 0.0),  # T2 starboard stern, surge
        Thruster([0.3, 0.0], 90.0),   # T3 bow tunnel, sway
        Thruster([-0.3, 0.0], 90.0),  # T4 stern tunnel, sway
    ]


@dc.dataclass
class ThrusterConfig:
    """Four horizontal thrusters on the hull (OPEN: layout, limits, dynamics).

    Default layout: two stern surge thrusters 0.1 m either side of the centre line and two
    sway tunnel thrusters at bow and stern, a common survey-AUV layout whose allocation
    matrix has full rank 3 with surge decoupled from sway and yaw. max_thrust 100 N is
    about a mid-size ROV thruster and 10x the paper's 10 N disturbance. time_constant
    0.1 s is a typical propeller-speed response (0 means no lag).
    """

    units: typing.List[Thruster] = dc.field(default_factory=_default_thrusters)
    max_thrust: float = 100.0
    time_constant: float = 0.1


@dc.dataclass
class JointMotorConfig:
    """Joint motors: first-order torque response and limits (OPEN).

    20 N m and 10 N m cover the arm's needs many times over (the task is slow); a 20 ms
    electrical + driver time constant is typical of a geared brushless joint.
    """

    max_torque: typing.List[float] = _f(20.0, 10.0)
    time_constant: float = 0.02


@dc.dataclass
class JointFrictionConfig:
    """Coulomb + viscous joint friction (OPEN values; paper: "Coulomb and viscous").

    tau_f = -(coulomb tanh(w / smoothing_velocity) + viscous w). The tanh smoothing keeps
    the vector field smooth for an explicit integrator; 0.05 rad/s puts the friction's
    linearised time constant near 10 ms on link 2 (inertia ~0.05 kg m^2), so the 10 ms
    controller step needs no sub-stepping. Smaller values approach true Coulomb friction at
    the cost of smaller steps.
    """

    enabled: bool = True
    coulomb: typing.List[float] = _f(0.2, 0.1)
    viscous: typing.List[float] = _f(0.3, 0.2)
    smoothing_velocity: float = 0.05


# ---------------------------------------------------------------- sensors
@dc.dataclass
class SensorConfig:
    """Measured q and v: first-order lag, then additive Gaussian noise held for one sample.

    Order of channels: [x, y, psi, th1, th2] for q and their rates for v. OPEN values: a
    10 ms lag (navigation filter / encoder filtering); noise 1 mm on position (acoustic
    and inertial fusion at short range), 1 mrad on heading, 0.1 mrad on joint encoders,
    and 2 mm/s, 2 mrad/s, 1 mrad/s on the rates.
    """

    dynamics_enabled: bool = True
    noise_enabled: bool = True
    time_constant_q: typing.List[float] = _f(0.01, 0.01, 0.01, 0.01, 0.01)
    time_constant_v: typing.List[float] = _f(0.01, 0.01, 0.01, 0.01, 0.01)
    noise_std_q: typing.List[float] = _f(1e-3, 1e-3, 1e-3, 1e-4, 1e-4)
    noise_std_v: typing.List[float] = _f(2e-3, 2e-3, 2e-3, 1e-3, 1e-3)
    sample_period: float = 0.01


# ---------------------------------------------------------------- disturbance
@dc.dataclass
class DisturbanceConfig:
    """External generalized disturbance d of eq. (1) (PAPER.md section 5).

    d(t) = constant + amplitude sin(2 pi frequency_hz t) on [x, y, psi, th1, th2] (N, N,
    N m, N m, N m). OPEN frame: "world" applies the first two components along the world
    axes (the paper writes d in the same generalized coordinates as tau, whose x, y are
    world axes); "body" applies them along the hull's axes. OPEN time dependence: the paper
    only gives a vector, so it is constant by default.
    """

    enabled: bool = True
    constant: typing.List[float] = _f(10.0, 5.0, 0.5, 0.2, 0.1)
    amplitude: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0)
    frequency_hz: float = 0.0
    frame: str = "world"


# ---------------------------------------------------------------- commands & start
@dc.dataclass
class OpenLoopCommand:
    """Commands used with `--controller none`: a constant hull wrench and joint torques."""

    body_wrench_B: typing.List[float] = _f(0.0, 0.0, 0.0)
    joint_torques: typing.List[float] = _f(0.0, 0.0)


@dc.dataclass
class InitialCondition:
    """Start pose (OPEN: the paper only fixes the end effector at (2.5, 0.5) m).

    Heading 0 and an elbow-bent arm (45 deg, -90 deg) keep the arm far from its singular
    straight posture; the vehicle position is solved so the end effector starts on the
    trajectory. Velocities start at zero (PAPER.md section 5).
    """

    end_effector_W: typing.List[float] = _f(2.5, 0.5)
    psi: float = 0.0
    th1: float = math.pi / 4
    th2: float = -math.pi / 2
    v: typing.List[float] = _f(0.0, 0.0, 0.0, 0.0, 0.0)


# ---------------------------------------------------------------- controllers
@dc.dataclass
class FuzzyPIDConfig:
    """PID-like fuzzy controller per task axis [x, y] (section 3.1; OPEN scaling factors).

    u_f = FLC(Ke e, Kd e'),  S_PID = K1 u_f + K2 integral(u_f) dt.
    Defaults match eq. (34)'s S = e' + 2 Lambda e + Lambda^2 integral(e) where the fuzzy
    surface is linear on average (u_f = E + dE at the set peaks): K1 Kd = 1,
    K1 Ke + K2 Kd = 2 Lambda, K2 Ke = Lambda^2, with Ke = 10 /m so that the inputs saturate
    at 10 cm of error (and 0.3 m/s of error rate). integral_limit (anti-windup) bounds
    |integral(u_f)| in s.
    """

    Ke: typing.List[float] = _f(10.0, 10.0)
    Kd: typing.List[float] = _f(10.0 / 3.0, 10.0 / 3.0)
    K1: typing.List[float] = _f(0.3, 0.3)
    K2: typing.List[float] = _f(0.9, 0.9)
    integral_limit: float = 20.0


@dc.dataclass
class PIDGains:
    """chi = KP e + KI integral(e) + KD e' per axis (eq. 44); integral_limit in m s."""

    KP: typing.List[float] = _f(3.4, 3.4)
    KI: typing.List[float] = _f(4.0, 4.0)
    KD: typing.List[float] = _f(1.0, 1.0)
    integral_limit: float = 1.0


def _lpid_gains():
    # OPEN: the paper's K'P = 3.4, K'I = 4, K'D = 1 read in SI (N/m, N/(m s), N s/m) leave
    # errors of metres even in ideal conditions (measured; docs/control.md), so they are
    # not SI gains on a task force. Rule used instead: in the family KP = KI = k,
    # KD = 0.12 k, the smallest k of {200, 500, 1000, 2000} that meets the paper's ideal-
    # condition criterion (max error after 5 s < 1 cm) with a 2x margin (< 5 mm):
    # k = 500 gives 2.7 mm (k = 200: 7.4 mm).
    return PIDGains(KP=[500.0, 500.0], KI=[500.0, 500.0], KD=[60.0, 60.0], integral_limit=1.0)


@dc.dataclass
class DisturbanceEstimatorConfig:
    """tau^_dis = Upsilon + Gamma mu' with eq. (22)'s update (section 3.2).

    s_coupling multiplies the eq.'s "- M^_mu^-1 S_PID" term (dimensionally loose: read as
    written in SI, 1; 0 gives the plain disturbance observer, see docs/control.md).
    The initial estimate is uniform in +/- initial_range N per axis, drawn from the seed.
    """

    enabled: bool = True
    s_coupling: float = 1.0
    initial_range: float = 1.0


@dc.dataclass
class NullSpaceConfig:
    """Posture task in the null space of the end-effector task (OPEN, docs/control.md).

    PID on [psi, th1, th2] as accelerations (1/s^2, 1/s, 1/s^3) through the nominal
    inverse dynamics: a ~2 rad/s loop; the integral rejects the constant null-space loads
    (current drag and disturbance on the hull) that would otherwise bend the arm.
    integral_limit bounds each integrated error (rad s). Nominal posture = the initial one.
    """

    kp: typing.List[float] = _f(4.0, 4.0, 4.0)
    kd: typing.List[float] = _f(4.0, 4.0, 4.0)
    ki: typing.List[float] = _f(2.0, 2.0, 2.0)
    integral_limit: float = 1.0


@dc.dataclass
class ControllerConfig:
    """Task-space controllers (sections 3-4): shared gains, model error, and blocks."""

    # Gains of section 4.3 (per axis): Kc, Lambda, Gamma.
    Kc: typing.List[float] = _f(5.0, 5.0)
    Lambda: typing.List[float] = _f(3.0, 3.0)
    Gamma: typing.List[float] = _f(2.0, 2.0)
    # The controller's model holds `uncertainty` x the true dynamic parameters (0.8:
    # 20 % parametric uncertainty); `uncertainty_factors` overrides single parameters
    # (names in auvms_drake.planar.task_space.UNCERTAIN_PARAMETERS).
    uncertainty: float = 0.8
    uncertainty_factors: typing.Dict[str, float] = dc.field(default_factory=dict)
    fuzzy: FuzzyPIDConfig = dc.field(default_factory=FuzzyPIDConfig)
    lpid: PIDGains = dc.field(default_factory=_lpid_gains)
    nlpid: PIDGains = dc.field(default_factory=PIDGains)
    estimator: DisturbanceEstimatorConfig = dc.field(default_factory=DisturbanceEstimatorConfig)
    null_space: NullSpaceConfig = dc.field(default_factory=NullSpaceConfig)
    trajectory: TrajectoryConfig = dc.field(default_factory=TrajectoryConfig)
    # "planar": the task model and redundancy resolution written out for this model
    # (planar/task_model.py, control/redundancy.py; the fast path). "general": the blocks
    # that serve any AUVMS (control/plant_task_model.py, control/force_split.py: a nominal
    # MultibodyPlant's mass matrix, Jacobians and bias terms), tested equal; 2.6x slower.
    task_model: str = "planar"
    # "blocks": one LeafSystem per block of Fig. 6, drawn by name in the diagram graph.
    # "fused": the same functions in one LeafSystem (fused_controller.py), bit-identical
    # outputs, about twice as fast per run: for batches.
    implementation: str = "blocks"


# ---------------------------------------------------------------- batches
@dc.dataclass
class Uniform:
    """Uniform on [low, high] (low == high fixes the value)."""

    low: float = 0.0
    high: float = 1.0


@dc.dataclass
class Normal:
    """Gaussian N(mean, std^2), truncated to [low, high] by redrawing."""

    mean: float = 0.0
    std: float = 1.0
    low: float = -math.inf
    high: float = math.inf


Distribution = typing.Union[Uniform, Normal]


@dc.dataclass
class MonteCarloConfig:
    """What `auvms montecarlo` randomizes, one independent draw per run (docs/batch.md).

    Draw i of a batch with seed s comes from numpy's generator seeded [s, 7, i]; every
    controller gets the same draws, so their comparison is paired. OPEN choices:
    - uncertainty_factor: each of the controller model's parameters
      (task_space.UNCERTAIN_PARAMETERS) gets its own factor; U(0.7, 1.3) brackets the
      paper's uniform 0.8 by model errors of either sign.
    - current_speed (m/s) and current_direction_deg (from the world x axis): U(0, 0.4)
      covers the paper's 0.22 m/s; a Gauss-Markov scenario keeps its type and gets its mean
      velocity drawn.
    - disturbance_scale multiplies the disturbance's constant vector d.
    - randomize_seed draws a new seed per run (sensor noise, Gauss-Markov current, the
      estimator's initial value).
    """

    runs: int = 100
    uncertainty_factor: Distribution = dc.field(default_factory=lambda: Uniform(0.7, 1.3))
    current_speed: Distribution = dc.field(default_factory=lambda: Uniform(0.0, 0.4))
    current_direction_deg: Distribution = dc.field(default_factory=lambda: Uniform(0.0, 360.0))
    disturbance_scale: Distribution = dc.field(default_factory=lambda: Uniform(0.5, 1.5))
    randomize_seed: bool = True
    # 3-D scenarios (the planar model has no restoring forces): the nominal buoyancy takes the
    # mass's drawn factor, so that a vehicle trimmed neutral is neutral to its controller as
    # well. OPEN (docs/results.md section 8): a trimmed vehicle's net buoyancy is what its
    # trim measures; drawn apart, U(0.7, 1.3) factors gave the model a net buoyancy of up to
    # half the weight, which the model-based laws fight until the thrusters saturate.
    tie_restoring_to_mass: bool = True


@dc.dataclass
class BatchConfig:
    """Where a sweep or Monte Carlo batch runs (the command line overrides both).

    workers: local processes, 0 = one per core. scheduler: a Dask distributed scheduler
    address ("tcp://host:8786"); empty runs on the local process pool.
    """

    workers: int = 0
    scheduler: str = ""


def _default_simulator_config():
    # OPEN: third-order Runge-Kutta at a fixed 10 ms step, the control and log period
    # (the controller forces a step boundary there anyway). Measured by
    # scripts/integrator_accuracy.py against RK5 at accuracy 1e-10: end-effector error
    # ~3e-6 m after 60 s, a thousand times below the paper's tracking errors, for ~20 %
    # less time than error-controlled RK3. Set use_error_control: true for that.
    return SimulatorConfig(
        integration_scheme="runge_kutta3",
        max_step_size=0.01,
        accuracy=1e-4,
        use_error_control=False,
    )


@dc.dataclass
class Scenario:
    """A whole run: plant effects, commands, start, and how to simulate and log."""

    name: str = "paper"
    seed: int = 0
    duration: float = 180.0
    # OPEN: controller (and thrust allocation) sample period; 100 Hz is a usual AUV
    # control rate and ten times faster than the fastest plant lag it must handle.
    control_period: float = 0.01
    log_period: float = 0.01
    initial: InitialCondition = dc.field(default_factory=InitialCondition)
    current: typing.Union[ConstantCurrent, GaussMarkovCurrent] = dc.field(default_factory=ConstantCurrent)
    drag: HydrodynamicDragConfig = dc.field(default_factory=HydrodynamicDragConfig)
    added_mass: AddedMassConfig = dc.field(default_factory=AddedMassConfig)
    water: WaterConfig = dc.field(default_factory=WaterConfig)
    thrusters: ThrusterConfig = dc.field(default_factory=ThrusterConfig)
    joint_motors: JointMotorConfig = dc.field(default_factory=JointMotorConfig)
    joint_friction: JointFrictionConfig = dc.field(default_factory=JointFrictionConfig)
    sensors: SensorConfig = dc.field(default_factory=SensorConfig)
    disturbance: DisturbanceConfig = dc.field(default_factory=DisturbanceConfig)
    open_loop: OpenLoopCommand = dc.field(default_factory=OpenLoopCommand)
    controller: ControllerConfig = dc.field(default_factory=ControllerConfig)
    simulator: SimulatorConfig = dc.field(default_factory=_default_simulator_config)
    montecarlo: MonteCarloConfig = dc.field(default_factory=MonteCarloConfig)
    batch: BatchConfig = dc.field(default_factory=BatchConfig)
