# The paper's uncertain condition: Londhe et al., "Robust task-space control of an AUVMS by
# PID-like fuzzy control scheme with disturbance estimator", Ocean Engineering 139 (2017),
# restated in PAPER.md. Values the paper gives are cited (Appendix A, section 5); those it
# leaves open are marked OPEN with the reason for the choice (docs/modeling.md, docs/control.md).
#   auvms run --scenario paper --controller proposed     (180 s; also table2, sweep, montecarlo)
name: paper
duration: 180.0
log_period: 0.01
model:
  # Planar AUV with a 2R arm (Appendix A's masses, inertias and lengths): q = [x, y, psi, th1, th2].
  file: package://auvms_drake/auvms_planar.urdf
  vehicle_body: hull
  tool_frame: end_effector
water:
  # The planar fast path (hand-expanded drag and exact added mass, auvms_drake/planar); the
  # general systems give the same run: --set water.implementation=separate (or fused).
  implementation: planar_fast
  bodies:
  # Hull, about its origin (the centre of mass), Fossen order [u, v, w, p, q, r]; Appendix A:
  # added mass Xudot 30, Yvdot 80, Nrdot 30; linear damping Xu 70, Yv 100, Yr 40, Nv 30,
  # Nr 50; quadratic Xuu 100, Yvv 200, Yrr 80, Nvv 60, Nrr 100 (row i: force i, column j:
  # the term in |nu_j| nu_j). Entries on w, p, q never act in the plane.
  - !Coefficients
    body: hull
    added_mass: [30.0, 80.0, 0.0, 0.0, 0.0, 30.0]
    linear_damping: [70.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                     0.0, 100.0, 0.0, 0.0, 0.0, 40.0,
                     0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                     0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                     0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                     0.0, 30.0, 0.0, 0.0, 0.0, 50.0]
    quadratic_damping: [100.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                        0.0, 200.0, 0.0, 0.0, 0.0, 80.0,
                        0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                        0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                        0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                        0.0, 60.0, 0.0, 0.0, 0.0, 100.0]
  # Links: Appendix A's [axial, normal, rotational] damping at each link's centre (the paper
  # prints them without units: read as N s/m, N s/m, N m s/rad); no added mass (OPEN: the
  # paper gives none; strip theory would give ~0.9 kg normal to link 1).
  - !Coefficients {body: link1, p_BoBr_B: [0.15, 0.0, 0.0], linear_damping: [0.5, 1.5, 0.0, 0.0, 0.0, 0.5]}
  - !Coefficients {body: link2, p_BoBr_B: [0.1, 0.0, 0.0], linear_damping: [0.3, 0.9, 0.0, 0.0, 0.0, 0.3]}
thrusters:
  # OPEN: layout, limits, dynamics. Two stern surge thrusters 0.1 m either side of the centre
  # line and two sway tunnel thrusters at bow and stern (a common survey-AUV layout; the
  # allocation has full rank on X, Y, N with surge decoupled from sway and yaw). 100 N is a
  # mid-size ROV thruster and 10x the paper's 10 N disturbance; 0.1 s a typical
  # propeller-speed response.
  units:
  - {name: t1, body: hull, p_BoT_B: [-0.4, 0.1, 0.0], axis_B: [1.0, 0.0, 0.0], max_forward: 100.0, max_reverse: 100.0, time_constant: 0.1}
  - {name: t2, body: hull, p_BoT_B: [-0.4, -0.1, 0.0], axis_B: [1.0, 0.0, 0.0], max_forward: 100.0, max_reverse: 100.0, time_constant: 0.1}
  - {name: t3, body: hull, p_BoT_B: [0.3, 0.0, 0.0], axis_B: [0.0, 1.0, 0.0], max_forward: 100.0, max_reverse: 100.0, time_constant: 0.1}
  - {name: t4, body: hull, p_BoT_B: [-0.3, 0.0, 0.0], axis_B: [0.0, 1.0, 0.0], max_forward: 100.0, max_reverse: 100.0, time_constant: 0.1}
joints:
  motors:
    # th1, th2 (the URDF has no transmissions: their torques enter as a generalized force).
    # OPEN: 20 N m and 10 N m cover the arm's needs many times over (the task is slow); a
    # 20 ms electrical + driver time constant is typical of a geared brushless joint.
    max_torque: [20.0, 10.0]
    time_constant: 0.02
  friction:
    # The paper: "Coulomb and viscous" (OPEN values). The tanh smoothing at 0.05 rad/s puts the
    # friction's linearised time constant near 10 ms on link 2 (~0.05 kg m^2), so the 10 ms
    # step needs no sub-stepping.
    enabled: true
    coulomb: [0.2, 0.1]
    viscous: [0.3, 0.2]
    smoothing_velocity: 0.05
# Section 5: a uniform current of (0.2, 0.1) m/s.
current: !ConstantCurrent {velocity_W: [0.2, 0.1, 0.0]}
# Section 5: d = [10, 5, 0.5, 0.2, 0.1] on [x, y, psi, th1, th2] (N, N, N m, N m, N m). OPEN
# frame: along the world axes (the paper writes d in tau's generalized coordinates, whose
# x, y are world axes); OPEN time dependence: constant (the paper gives a vector).
disturbances:
- !Wrench {body: hull, frame: world, wrench: [10.0, 5.0, 0.0, 0.0, 0.0, 0.5]}
- !JointTorques {joints: [th1, th2], constant: [0.2, 0.1]}
sensors:
  # OPEN: a 10 ms first-order lag (navigation filter / encoder filtering), then noise held
  # for one 10 ms sample: 1 mm on position (acoustic and inertial fusion at short range),
  # 1 mrad on heading, 0.1 mrad on the joint encoders; 2 mm/s, 2 mrad/s, 1 mrad/s on rates.
  dynamics_enabled: true
  noise_enabled: true
  time_constant_q: 0.01
  time_constant_v: 0.01
  position_std: 0.001
  attitude_std: 0.001
  joint_angle_std: 0.0001
  linear_rate_std: 0.002
  angular_rate_std: 0.002
  joint_rate_std: 0.001
  sample_period: 0.01
open_loop: {joint_torques: [0.0, 0.0]}
initial:
  # The paper fixes only the end effector's start, (2.5, 0.5) m (section 5). OPEN: heading 0
  # and an elbow-bent arm (45 deg, -90 deg), far from the arm's singular straight posture;
  # the vehicle's position is solved to put the tool there. Velocities start at zero.
  p_WT: [2.5, 0.5, 0.0]
  joint_positions: [0.7853981633974483, -1.5707963267948966]
controller:
  # OPEN: 100 Hz, a usual AUV control rate, ten times faster than the fastest plant lag.
  period: 0.01
  # The planar fast path of the task model (auvms_drake/planar); --set
  # controller.task_model=general gives the same run through the general blocks.
  task_model: planar
  # Section 4.3's gains, per task axis [x, y].
  Kc: [5.0]
  Lambda: [3.0]
  Gamma: [2.0]
  # "The controller's model holds 80 % of the true values" (20 % parametric uncertainty).
  uncertainty: 0.8
  # OPEN: the paper's K'P = 3.4, K'I = 4, K'D = 1 read in SI as force gains leave errors of
  # metres even in the ideal condition (measured, docs/control.md 7), so they are not SI gains
  # on a task force. Rule: in the family KP = KI = k, KD = 0.12 k, the smallest k of
  # {200, 500, 1000, 2000} that meets the paper's ideal-condition criterion (max error after
  # 5 s < 1 cm) with a 2x margin (< 5 mm): k = 500 gives 2.7 mm (k = 200: 7.4 mm).
  lpid: {KP: [500.0], KI: [500.0], KD: [60.0], integral_limit: 1.0}
  # Section 5: the estimator starts at a random value in +/- 1 N per axis (from the seed).
  estimator: {initial_range: 1.0}
  trajectory:
    # Eqs. (42)-(43) (PAPER.md section 5), points in W: cubic steps and quarter arcs at
    # 3 deg/s; the printed coefficients are these steps rounded (tests/test_trajectory.py).
    start_W: [2.5, 0.5]
    offsets: false
    segments:
    - {kind: step, to: [2.5, 2.5], duration: 30.0, time_law: cubic}
    - {kind: arc, center: [2.5, 1.7], angle_deg: 90.0, duration: 30.0, time_law: linear}
    - {kind: arc, center: [0.9, 1.7], angle_deg: -90.0, duration: 30.0, time_law: linear}
    - {kind: step, to: [-1.5, 3.0], duration: 30.0, time_law: cubic}
    - {kind: step, to: [-1.5, -0.5], duration: 30.0, time_law: cubic}
    - {kind: step, to: [2.5, 0.5], duration: 30.0, time_law: cubic}
simulator:
  # OPEN: third-order Runge-Kutta at a fixed 10 ms step, the control and log period.
  # Measured by scripts/integrator_accuracy.py against RK5 at accuracy 1e-10: end-effector
  # error ~3e-6 m after 60 s, a thousand times below the paper's tracking errors, for ~20 %
  # less time than error-controlled RK3.
  integration_scheme: runge_kutta3
  max_step_size: 0.01
  accuracy: 0.0001
  use_error_control: false
